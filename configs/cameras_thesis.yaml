# The thesis' two scaled orthographic cameras (docs/model.md, section 3).
# Overhead camera 1 m above the top planes of joints 1, 2; side camera 0.5 m from the
# prismatic axis. Only the object-space pixel size matters.
cameras:
  overhead:
    pixel_size: 0.001      # m/px
    center: [1024, 1024]   # I0, J0: image of the base axis, px (middle of a 2048 px image)
    rounding: nearest      # nearest | floor
  side:
    pixel_size: 0.0005     # m/px
    center: 0              # K0: image of z = 0, px
    rounding: nearest
