// _core.ViewerStart: what the interactive viewer (python/dualhex/viewer.py) takes from the
// runner, so that it flies the scenario of dualhex-sim run and not a Python copy of it.
//
// It makes the run's own runner::Simulation (model with the scenario's plugin config and the
// variant's imperfections, the controller with the scenario's gains, sensors, estimator, air,
// faults, rotors at hover, battery) and hands the viewer:
//   - the compiled model as MJB bytes: the viewer's MjModel is that model, byte for byte;
//   - the initial state, mj_getState(mjSTATE_INTEGRATION), for mj_setState at start and reset;
//   - attach(): the per-mjData settings of the runner's plugin object (controller, sensors,
//     estimator, air) copied into the plugin object of the viewer's mjData, as mj_copyData's
//     plugin copy does, but with the trajectory cleared: the viewer's reference goes through
//     the mocap ghost and the feedforward slots, so that a drag of the ghost moves it;
//   - reference(t): evaluate_reference of the scenario, as the ghost pose and the feedforward
//     the plugin takes (plugin/README.md, "Modes and the reference");
//   - push_wrench(t): the runner's apply_pushes at time t.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>

#include "bindings.h"
#include "dualhex/controller/body_controller.h"
#include "dualhex/controller/geometry.h"
#include "dualhex/controller/reference.h"
#include "dualhex/plugin/vehicle_plugin.h"
#include "runner/flight_core.h"
#include "runner/run.h"
#include "runner/scenario.h"
#include "runner/simulation.h"

namespace dualhex::python {
namespace {

namespace nb = nanobind;
using runner::VehicleVariant;
using Array = nb::ndarray<nb::numpy, double, nb::ndim<1>>;

// Everything mj_step reads (FULLPHYSICS with ctrl, applied forces, mocap, warm start): the
// viewer's flight from it is the runner's from its Simulation.
constexpr int kStateSpec = mjSTATE_INTEGRATION;

Array array_of(const double* x, size_t n) {
  double* data = new double[n > 0 ? n : 1];
  for (size_t i = 0; i < n; ++i) data[i] = x[i];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Array(data, {n}, owner);
}

class ViewerStart {
 public:
  ViewerStart(const runner::Scenario& sc, const std::optional<std::string>& vehicle) {
    VehicleVariant variant = sc.variant;
    if (vehicle) {
      if (*vehicle == runner::variant_name(VehicleVariant::kNominal)) {
        variant = VehicleVariant::kNominal;
      } else if (*vehicle == runner::variant_name(VehicleVariant::kImperfect)) {
        variant = VehicleVariant::kImperfect;
      } else {
        throw nb::value_error(("vehicle '" + *vehicle + "' is not allowed; allowed: nominal, imperfect").c_str());
      }
    }
    std::string error;
    {
      nb::gil_scoped_release release;
      sim_ = runner::Simulation::create(sc, variant, &error);
    }
    if (!sim_) throw nb::value_error(error.c_str());
    const runner::Simulation& s = *sim_;
    state_.resize(mj_stateSize(s.model(), kStateSpec));
    mj_getState(s.model(), s.data(), state_.data(), kStateSpec);
  }

  nb::bytes model_binary() const {
    const mjModel* m = sim_->model();
    const mjtSize n = mj_sizeModel(m);
    std::vector<char> buffer(static_cast<size_t>(n));
    mj_saveModel(m, nullptr, buffer.data(), n);
    return nb::bytes(buffer.data(), buffer.size());
  }

  Array state() const { return array_of(state_.data(), state_.size()); }

  // The viewer's model and data by address (MjModel._address, MjData._address of the mujoco
  // bindings: one libmujoco and one plugin library in the process, python/dualhex/_paths.py).
  void attach(std::uintptr_t model_address, std::uintptr_t data_address) const {
    const mjModel* pm = reinterpret_cast<const mjModel*>(model_address);
    mjData* pd = reinterpret_cast<mjData*>(data_address);
    const mjModel* m = sim_->model();
    const int mine = mj_stateSize(pm, kStateSpec), theirs = mj_stateSize(m, kStateSpec);
    if (mine != theirs || pm->nq != m->nq || pm->nv != m->nv || pm->na != m->na || pm->nmocap != m->nmocap ||
        pm->npluginstate != m->npluginstate) {
      throw nb::value_error((sim_->scenario().model_path + ": the viewer's model does not match the runner's: state size " +
                             std::to_string(mine) + " vs " + std::to_string(theirs) + " (mjSTATE_INTEGRATION), nq " +
                             std::to_string(pm->nq) + " vs " + std::to_string(m->nq) + ", npluginstate " +
                             std::to_string(pm->npluginstate) + " vs " + std::to_string(m->npluginstate) +
                             "; load it from model_binary()")
                                .c_str());
    }
    plugin::VehiclePlugin* p = plugin::VehiclePlugin::of(pm, pd);
    if (!p) throw nb::value_error("the viewer's data has no dualhex.vehicle plugin object");
    *p = sim_->plugin();  // the copy of engine_plugin.cc's Glue::copy
    mj_setState(pm, pd, state_.data(), kStateSpec);
  }

  // (p_W, ghost quaternion w x y z, v_W, a_W, w_B, dw_B) of the reference at t; the ghost's
  // yaw turned by yaw_offset (a drag). The quaternion is the plugin's own set_mocap_pose's.
  nb::tuple reference(double t, double yaw_offset) const {
    const control::ReferenceSample r = control::evaluate_reference(sim_->scenario().reference, t);
    const Eigen::Quaterniond q(control::rotation_from_euler_zyx(r.euler_rad[0], r.euler_rad[1], r.euler_rad[2] + yaw_offset));
    const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
    // The plugin maps these back to Euler rates with the inverse of this map (vehicle_plugin.cc
    // reference_sample), so they reach the controller as the trajectory's own.
    const control::Vec3 w = control::body_rate_from_euler_rates(r.euler_rad, r.euler_rate_rad_s);
    const control::Vec3 dw = control::body_rate_from_euler_rates(r.euler_rad, r.euler_acc_rad_s2);
    return nb::make_tuple(array_of(r.p_W.data(), 3), array_of(quat, 4), array_of(r.v_W.data(), 3),
                          array_of(r.a_W.data(), 3), array_of(w.data(), 3), array_of(dw.data(), 3));
  }

  // (force W N, torque W N m) the runner's pushes apply at t (apply_pushes on the runner's
  // own, never stepped, mjData at that time; its time and forces are put back).
  nb::tuple push_wrench(double t) {
    mjData* d = sim_->data();
    const int body = sim_->plugin().vehicle().fuselage_body;
    double* xfrc = d->xfrc_applied + 6 * body;
    const double t0 = d->time;
    double saved[6];
    for (int k = 0; k < 6; ++k) saved[k] = xfrc[k];
    d->time = t;
    runner::apply_pushes(d, body, sim_->scenario().pushes);
    nb::tuple out = nb::make_tuple(array_of(xfrc, 3), array_of(xfrc + 3, 3));
    for (int k = 0; k < 6; ++k) xfrc[k] = saved[k];
    d->time = t0;
    return out;
  }

  const runner::Scenario& scenario() const { return sim_->scenario(); }

 private:
  std::unique_ptr<runner::Simulation> sim_;
  std::vector<double> state_;
};

}  // namespace

void bind_viewer(nb::module_& m) {
  nb::class_<ViewerStart>(m, "ViewerStart", "The runner's Simulation of a scenario, for the viewer (viewer_bindings.cc).")
      .def(nb::init<const runner::Scenario&, const std::optional<std::string>&>(), nb::arg("scenario"),
           nb::arg("vehicle") = nb::none(), "runner::Simulation::create; ValueError with its message")
      .def("model_binary", &ViewerStart::model_binary, "the compiled model as MJB bytes (mj_saveModel)")
      .def("initial_state", &ViewerStart::state, "the initial state, mj_getState(mjSTATE_INTEGRATION)")
      .def_prop_ro_static("state_spec", [](nb::handle) { return kStateSpec; }, "mjSTATE_INTEGRATION")
      .def("attach", &ViewerStart::attach, nb::arg("model_address"), nb::arg("data_address"),
           "the runner's plugin settings (no trajectory) and the initial state into the viewer's mjData")
      .def("reference", &ViewerStart::reference, nb::arg("t"), nb::arg("yaw_offset") = 0.0,
           "(p_W, quat, v_W, a_W, w_B, dw_B) of the scenario's reference at t")
      .def("push_wrench", &ViewerStart::push_wrench, nb::arg("t"), "(force, torque) of the pushes at t, world")
      .def_prop_ro("name", [](const ViewerStart& v) { return v.scenario().name; })
      .def_prop_ro("model_path", [](const ViewerStart& v) { return v.scenario().model_path; });
}

}  // namespace dualhex::python
