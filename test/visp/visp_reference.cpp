// vservo-visp-reference: ViSP's four-point visual servo (test/visp/visp_four_points.hpp), one CSV
// row per iteration on standard output, to compare the simulator's kinematic IBVS/PBVS against
// (test/visp_compare.py). A test tool, not part of the simulator.
//
// How ViSP 3.5 computes the law (modules/vs/src/vpServo.cpp, vpAdaptiveGain.cpp):
//   e1 = J^+ (s - s*), J = L cVe eJe (identity twists for EYEINHAND_CAMERA: J = L), and
//   computeControlLaw():  v = -lambda(e1) e1
//   computeControlLaw(t): v = -lambda(e1) e1 + lambda(e1) e1_initial exp(-mu t)
// where e1_initial is e1 stored at the first call and again at every call with |t| < DBL_EPSILON
// (so t = 0 refreshes it), and lambda(e1) is the adaptive gain evaluated at the INFINITY norm of
// e1 = J^+ e (a twist: m/s and rad/s per unit gain), not at the 2-norm of the feature error:
//   lambda(x) = (l0 - linf) exp(-l0' x / (l0 - linf)) + linf,  x = ||J^+ e||_inf
// (vpAdaptiveGain(l0, linf, l0'); a constant gain c is a = 0, b = 1, c: lambda = c; when
// l0 == linf the exponent's coefficient is 0, a constant l0). Both terms use the same current
// lambda(e1). The DESIRED interaction matrix is computed once, at the first call; MEAN is
// (L(s) + L(s*)) / 2.
// vpSimulatorCamera moves by the exponential map wMc <- wMc exp(v dt) (constant twist over the
// step) after scaling v down to 1 m/s and 90 deg/s on every axis; a velocity over those limits is
// reported here as an error (exit 3) rather than silently clipped, since the classical law has no
// limit (ViSP would also print its warning to standard output, into the CSV).

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "visp_four_points.hpp"

namespace {

const char* const usage =
    "usage: vservo-visp-reference [--scheme ibvs|pbvs] [--interaction current|desired|mean]\n"
    "                             [--gain G | --adaptive L0,LINF,SLOPE0] [--mu MU]\n"
    "                             [--iterations N] [--threshold E]\n"
    "ViSP's four-point visual servo (tutorial-ibvs-4pts.cpp; PBVS: c*_t_c and theta u of c*_R_c),\n"
    "vpSimulatorCamera at 0.040 s. One CSV row per iteration k on standard output, before its\n"
    "velocity is applied:\n"
    "  iter,t,cmo_tx,cmo_ty,cmo_tz,cmo_tux,cmo_tuy,cmo_tuz,e_norm,v_x,v_y,v_z,w_x,w_y,w_z\n"
    "t = 0.04 k s; cmo = the camera-to-object pose (m, theta u rad); e_norm = |s - s*| (2-norm);\n"
    "v, w the commanded camera twist in the camera frame (m/s, rad/s).\n"
    "  --scheme S          ibvs (default) or pbvs\n"
    "  --interaction M     current (default), desired or mean (vpServo::CURRENT, DESIRED, MEAN)\n"
    "  --gain G            constant gain (default 0.5)\n"
    "  --adaptive A,B,C    vpAdaptiveGain(gain at 0, gain at infinity, slope at 0)\n"
    "  --mu MU             smooth start: computeControlLaw(t) with setMu(MU)\n"
    "  --iterations N      at most N iterations (default 150)\n"
    "  --threshold E       stop at the first row with e_norm < E, its velocity not applied\n"
    "                      (default 0: never)\n"
    "Exit: 0 done, 2 bad command line, 3 a velocity over vpSimulatorCamera's limits, 1 ViSP error.\n";

[[noreturn]] void bad(const std::string& what) {
  std::fprintf(stderr, "vservo-visp-reference: %s (see --help)\n", what.c_str());
  std::exit(2);
}

double number(const std::string& opt, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(x))
    bad(opt + ": not a number: '" + text + "'");
  return x;
}

std::vector<double> numbers(const std::string& opt, const std::string& text) {
  std::vector<double> out;
  std::string::size_type at = 0;
  for (;;) {
    const auto comma = text.find(',', at);
    out.push_back(number(opt, text.substr(at, comma - at)));
    if (comma == std::string::npos) return out;
    at = comma + 1;
  }
}

struct Options {
  vservo_visp::Scheme scheme = vservo_visp::Scheme::ibvs;
  vpServo::vpServoIteractionMatrixType interaction = vpServo::CURRENT;
  vpAdaptiveGain gain{0.5};
  bool smooth = false;
  double mu = 4.0;
  long iterations = 150;
  double threshold = 0.0;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string opt = argv[i];
    if (opt == "-h" || opt == "--help") {
      std::fputs(usage, stdout);
      std::exit(0);
    }
    if (i + 1 == argc) bad("unknown option or missing value: '" + opt + "'");
    const std::string val = argv[++i];
    if (opt == "--scheme") {
      if (val != "ibvs" && val != "pbvs") bad("--scheme: ibvs or pbvs, not '" + val + "'");
      o.scheme = val == "ibvs" ? vservo_visp::Scheme::ibvs : vservo_visp::Scheme::pbvs;
    } else if (opt == "--interaction") {
      if (val == "current") o.interaction = vpServo::CURRENT;
      else if (val == "desired") o.interaction = vpServo::DESIRED;
      else if (val == "mean") o.interaction = vpServo::MEAN;
      else bad("--interaction: current, desired or mean, not '" + val + "'");
    } else if (opt == "--gain") {
      o.gain.initFromConstant(number(opt, val));
    } else if (opt == "--adaptive") {
      const std::vector<double> g = numbers(opt, val);
      if (g.size() != 3) bad("--adaptive: three numbers A,B,C");
      o.gain.initStandard(g[0], g[1], g[2]);
    } else if (opt == "--mu") {
      o.smooth = true;
      o.mu = number(opt, val);
    } else if (opt == "--iterations") {
      const double n = number(opt, val);
      if (n < 0 || n != std::floor(n) || n > 1e9) bad("--iterations: a count, not '" + val + "'");
      o.iterations = static_cast<long>(n);
    } else if (opt == "--threshold") {
      o.threshold = number(opt, val);
    } else {
      bad("unknown option '" + opt + "'");
    }
  }
  return o;
}

// True when ViSP's simulator would scale v down (vpRobot::saturateVelocities).
bool over_limits(const vpSimulatorCamera& robot, const vpColVector& v) {
  for (unsigned i = 0; i < 6; ++i)
    if (std::fabs(v[i]) > (i < 3 ? robot.getMaxTranslationVelocity() : robot.getMaxRotationVelocity()))
      return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    vservo_visp::FourPointServo servo(o.scheme, o.interaction, o.gain);
    servo.task.setMu(o.mu);
    std::puts("iter,t,cmo_tx,cmo_ty,cmo_tz,cmo_tux,cmo_tuy,cmo_tuz,e_norm,v_x,v_y,v_z,w_x,w_y,w_z");
    for (long k = 0; k < o.iterations; ++k) {
      const double t = static_cast<double>(k) * vservo_visp::sampling_time;
      const vpColVector v = servo.control(o.smooth ? t : -1.0);
      const double e_norm = std::sqrt(servo.task.getError().sumSquare());
      const vpTranslationVector ct = servo.cMo.getTranslationVector();
      const vpThetaUVector ctu = servo.cMo.getThetaUVector();
      std::printf("%ld,%.17g", k, t);
      for (unsigned i = 0; i < 3; ++i) std::printf(",%.17g", ct[i]);
      for (unsigned i = 0; i < 3; ++i) std::printf(",%.17g", ctu[i]);
      std::printf(",%.17g", e_norm);
      for (unsigned i = 0; i < 6; ++i) std::printf(",%.17g", v[i]);
      std::putchar('\n');
      if (e_norm < o.threshold) break;  // converged: checked before commanding
      if (over_limits(servo.robot, v)) {
        std::fprintf(stderr, "vservo-visp-reference: iteration %ld: velocity over vpSimulatorCamera's "
                     "limits (1 m/s, 90 deg/s): it would be scaled down\n", k);
        return 3;
      }
      servo.apply(v);
    }
  } catch (const vpException& e) {
    std::fprintf(stderr, "vservo-visp-reference: ViSP: %s\n", e.getMessage());
    return 1;
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}
