#pragma once
// The small plant interface a Cartesian controller sees (DESIGN.md): the control point's
// position and velocity, the inertia the controller assumes there (the operational-space
// inertia Lambda, thesis 2.68, or a point mass), and the measured external force. The same
// laws run on the 1-D/2-D point masses (thesis 2.1.6, 3.1.4) and, later, on the Panda, where
// the command maps to joint torques as tau_d = J^T f_cmd_W + C qdot + g (2.65).
#include <Eigen/Core>

namespace clampsim::control {

struct CartesianState {
  double t = 0;              // s
  Eigen::VectorXd p_W;       // control point position, m (dimension s = 1..3)
  Eigen::VectorXd v_W;       // its velocity, m/s
  Eigen::MatrixXd Lambda;    // inertia seen by the controller, kg (s x s)
  Eigen::VectorXd f_ext_W;   // measured external force on the control point, N
};

}  // namespace clampsim::control
