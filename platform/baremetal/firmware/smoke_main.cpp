// Smoke image: proves that the toolchain, start-up, FPU, Eigen fixed-size algebra in the target's
// scalar, the loopback CAN transport and semihosting output work together, heap-free.
// Prints its results and exits 0 if its own checks pass (1 otherwise).
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>

#include "minorctl/board/board.hpp"
#include "minorctl/can/loopback.hpp"

namespace {

using minorctl::board::Scalar;
using Matrix23 = Eigen::Matrix<Scalar, 2, 3>;
using Matrix32 = Eigen::Matrix<Scalar, 3, 2>;
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

bool g_all_ok = true;

void check(const char* what, bool ok) {
  minorctl::board::print(ok ? "ok   " : "FAIL ");
  minorctl::board::print(what);
  minorctl::board::print("\n");
  g_all_ok = g_all_ok && ok;
}

// Planar three-link arm (unit links): the 2x3 position Jacobian, the shape the control core uses.
Matrix23 planar_jacobian(const Vector3& q_rad) {
  const Scalar a1 = q_rad(0);
  const Scalar a12 = q_rad(0) + q_rad(1);
  const Scalar a123 = a12 + q_rad(2);
  Matrix23 j;
  j(0, 2) = -std::sin(a123);
  j(1, 2) = std::cos(a123);
  j(0, 1) = j(0, 2) - std::sin(a12);
  j(1, 1) = j(1, 2) + std::cos(a12);
  j(0, 0) = j(0, 1) - std::sin(a1);
  j(1, 0) = j(1, 1) + std::cos(a1);
  return j;
}

}  // namespace

int main() {
  using minorctl::board::print_line;
  print_line("scalar_bytes", static_cast<std::int64_t>(sizeof(Scalar)));

  // volatile: the compiler must not fold sin/cos at compile time; the image has to link libm's.
  static volatile Scalar q0_rad = Scalar(0.3);
  const Scalar q0_read_rad = q0_rad;
  const Vector3 q_rad(q0_read_rad, Scalar(-0.7), Scalar(1.1));
  const Vector3 qd_rad_s(Scalar(0.5), Scalar(0.25), Scalar(-1.0));
  const Matrix23 j = planar_jacobian(q_rad);
  const Vector2 xd_m_s = j * qd_rad_s;
  print_line("xd_x_m_s", xd_m_s(0));
  print_line("xd_y_m_s", xd_m_s(1));

  const Matrix2 jjt = j * j.transpose();
  const Matrix2 jjt_inv = jjt.inverse();
  const Matrix32 j_pinv = j.transpose() * jjt_inv;  // right pseudoinverse J^T (J J^T)^-1
  print_line("det_jjt", jjt.determinant());
  print_line("jpinv_00", j_pinv(0, 0));
  print_line("jpinv_21", j_pinv(2, 1));

  const Eigen::LDLT<Matrix2> ldlt(jjt);  // vector right-hand side: no heap fallback is linked
  const Vector2 y = ldlt.solve(xd_m_s);
  print_line("ldlt_y0", y(0));
  print_line("ldlt_y1", y(1));

  const Scalar tolerance = Scalar(100) * Eigen::NumTraits<Scalar>::epsilon();
  check("J * pinv(J) = I", ((j * j_pinv) - Matrix2::Identity()).cwiseAbs().maxCoeff() < tolerance);
  check("LDLT solve = inverse product", (y - jjt_inv * xd_m_s).cwiseAbs().maxCoeff() < tolerance);
  check("minimum-norm qd reproduces xd",
        (j * (j_pinv * xd_m_s) - xd_m_s).cwiseAbs().maxCoeff() < tolerance);

  // A frame through the in-memory bus, as the CANopen codec will send it.
  minorctl::can::LoopbackBus<4> bus;
  auto controller = bus.endpoint<0>();
  auto drive = bus.endpoint<1>();
  minorctl::can::Frame sent{};
  sent.id = 0x201;  // RPDO1 of node 1
  sent.dlc = 2;
  sent.data[0] = 0x0F;  // controlword "enable operation"
  bus.set_time_ns(2'000'000u);
  const bool sent_ok = controller.send(sent) == minorctl::can::IoStatus::kOk;
  minorctl::can::Received got{};
  const bool got_ok = drive.receive(got, 0) == minorctl::can::IoStatus::kOk;
  check("loopback frame delivered",
        sent_ok && got_ok && got.frame == sent && got.timestamp_ns == 2'000'000u);
  check("sender does not see its own frame",
        controller.receive(got, 0) == minorctl::can::IoStatus::kTimeout);

  print_line("stack_peak_bytes", static_cast<std::int64_t>(minorctl::board::stack_peak_bytes()));
  minorctl::board::print(g_all_ok ? "SMOKE PASSED\n" : "SMOKE FAILED\n");
  if (!g_all_ok) minorctl::board::exit(minorctl::board::ExitCode::kCheckFailed);
  return 0;
}
