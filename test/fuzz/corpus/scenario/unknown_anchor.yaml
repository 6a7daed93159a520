robot: *nowhere
