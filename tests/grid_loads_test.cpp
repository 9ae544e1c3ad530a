// The blade element's loads on the whole load grid at once (BladeElementAerodynamics::
// loads_on_grid, vectorized over chunks of stations: blade_element_grid.cpp, bemt_batch.cpp)
// against the same loads one station at a time (station_loads), which the rest of the suite
// checks against closed forms and momentum theory. They must agree to the BEMT tolerance
// along a trajectory of warm-started evaluations, for every grid size (full chunks, a
// partial one, a single station), with and without twist, tip loss and several blades, and
// where stations leave the vectorized loops (a root not turning forward, a descent in the
// vortex-ring state, a Newton step that is not accepted at once). Errors are the same.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rotorbeam/aero/aerodynamics_factory.hpp"
#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/aero/flat_plate.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kHubRadius = 0.1;  // [m]
constexpr double kLength = 1.0;     // [m]

struct Case {
  InflowKind inflow;
  int blades;
  double twist;  // [rad]
  bool tip_loss;
  int stations;
};

std::string describe(const Case& c) {
  return std::string(to_string(c.inflow)) + ", N_b = " + std::to_string(c.blades) +
         ", twist = " + std::to_string(c.twist / kDegree) + " deg, tip loss " +
         (c.tip_loss ? "on" : "off") + ", " + std::to_string(c.stations) + " stations";
}

std::unique_ptr<BladeElementAerodynamics> make_model(const Case& c) {
  BladeElementOptions o;
  o.inflow = c.inflow;
  o.num_blades = c.blades;
  o.twist = c.twist;
  o.tip_loss = c.tip_loss;
  return make_blade_element(1.2, 0.025, 8.0 * kDegree, kHubRadius, kLength,
                            std::make_shared<LinearPolar>(5.73, -1.0 * kDegree, 0.01, 0.002, 1.0),
                            o);
}

// Station g of `size`, the tip included, and the section speeds of a rotor at Ω [rad/s]
// climbing at V [m/s] with a flapping beam (phase t [s]): U_t = (r + x)Ω − v̇ sin α,
// U_p = V + v̇ cos α (docs/model.md (D3)), v̇ growing along the span.
struct Grid {
  Eigen::VectorXd x, tangential, vertical;
};
Grid grid_at(int size, double spin, double climb, double t) {
  Grid grid{Eigen::VectorXd(size), Eigen::VectorXd(size), Eigen::VectorXd(size)};
  for (int g = 0; g < size; ++g) {
    const double x = size == 1 ? 0.6 * kLength : kLength * g / (size - 1);
    const double flap = 0.3 * (x / kLength) * std::sin(40.0 * t + 3.0 * x);  // v̇ [m/s]
    grid.x[g] = x;
    grid.tangential[g] = (kHubRadius + x) * spin - flap * std::sin(8.0 * kDegree);
    grid.vertical[g] = climb + flap * std::cos(8.0 * kDegree);
  }
  return grid;
}

// Walks 40 evaluations of a short trajectory (steps of 75 µs, as the RK4 stages of a run,
// then a jump) and compares the grid's loads and warm starts with the one-station path's.
void expect_grid_matches_stations(const Case& c, double spin, double climb, double inflow) {
  SCOPED_TRACE(describe(c));
  const auto blade = make_model(c);
  const BladeElementAerodynamics& model = *blade;
  const auto size = static_cast<std::size_t>(c.stations);
  std::vector<InflowStart> grid_starts(size), station_starts(size);
  std::vector<SectionLoads> grid_loads(size);
  for (int k = 0; k < 40; ++k) {
    const double t = k < 30 ? 75e-6 * k : 0.01 * k;
    const Grid grid = grid_at(c.stations, spin * (1.0 + 0.02 * t), climb, t);
    model.loads_on_grid(grid.x, grid.tangential, grid.vertical, inflow, grid_starts, grid_loads);
    double largest = 0.0;
    std::vector<SectionLoads> expected(size);
    for (std::size_t g = 0; g < size; ++g) {
      const auto i = static_cast<Eigen::Index>(g);
      expected[g] = model.station_loads(grid.x[i], grid.tangential[i], grid.vertical[i] + inflow,
                                        station_starts[g]);
      largest = std::max({largest, std::abs(expected[g].lift), std::abs(expected[g].drag)});
    }
    ASSERT_GT(largest, 0.0);
    // Both solves end within 1e-13 rad of the root: the loads within ~1e-12 of their size.
    const double tolerance = 1e-10 * largest;
    for (std::size_t g = 0; g < size; ++g) {
      SCOPED_TRACE("evaluation " + std::to_string(k) + ", station " + std::to_string(g));
      EXPECT_NEAR(grid_loads[g].lift, expected[g].lift, tolerance);
      EXPECT_NEAR(grid_loads[g].drag, expected[g].drag, tolerance);
      EXPECT_NEAR(grid_loads[g].normal, expected[g].normal, tolerance);
      if (c.inflow == InflowKind::bem && std::isfinite(station_starts[g].inflow_angle)) {
        EXPECT_NEAR(grid_starts[g].inflow_angle, station_starts[g].inflow_angle, 1e-12);
      }
    }
  }
}

TEST(GridLoads, EqualTheOneStationLoadsForEveryGridSizeAndOption) {
  for (const InflowKind inflow : {InflowKind::none, InflowKind::bem}) {
    for (const int stations : {1, 7, 8, 9, 21}) {
      expect_grid_matches_stations({inflow, 1, 0.0, true, stations}, 80.0, 0.2, 0.0);
    }
    expect_grid_matches_stations({inflow, 3, -8.0 * kDegree, true, 21}, 80.0, 0.5, 0.0);
    expect_grid_matches_stations({inflow, 2, 4.0 * kDegree, false, 17}, 60.0, 2.0, 0.0);
  }
}

// The uniform inflow's loads when the caller adds v_i itself (loads_on_grid at U_p + v_i), and the
// uniform thrust pass behind the solve (its answer against momentum theory is
// tests/blade_element_test.cpp's).
TEST(GridLoads, AddTheUniformInflowToEveryStation) {
  expect_grid_matches_stations({InflowKind::uniform, 3, -8.0 * kDegree, true, 21}, 80.0, 0.2, 0.7);
}

// The uniform inflow solved from its prediction (StationLoadBuffers with a memory: the last
// solve's v_i, partials and the lift's rates per station) along a trajectory of small steps
// with jumps, in climb (the step on the momentum equation's polynomial form, (D70b)) and in
// descent through the vortex-ring state (the step on g itself): v_i, thrust and every
// station's loads equal those of a solve without memory (from v_i = 0, so by find_root_newton
// to 1e-12 m/s) to the tolerance, and the small steps take one pass over the stations.
TEST(GridLoads, PredictedUniformInflowEqualsTheSolveWithoutMemory) {
  for (const auto& [blades, climb_start] : {std::pair{1, 0.2}, {3, 0.2}, {1, -0.5}, {3, -0.5}}) {
    const auto blade = make_model({InflowKind::uniform, blades, -8.0 * kDegree, true, 21});
    const BladeElementAerodynamics& model = *blade;
    const std::size_t size = 21;
    Eigen::VectorXd weights = Eigen::VectorXd::Constant(21, kLength / 20.0);
    weights[0] = weights[20] = 0.5 * kLength / 20.0;
    std::vector<SectionLoads> loads(size), by_inflow(size), plain_loads(size), plain_by(size);
    std::vector<double> lift_rate_tangential(size), lift_rate_vertical(size);
    UniformInflowMemory memory;
    const StationLoadBuffers kept{loads, by_inflow, lift_rate_tangential, lift_rate_vertical,
                                  &memory};
    int one_pass = 0, small_steps = 0;
    for (int k = 0; k < 60; ++k) {
      const bool jump = k % 20 == 19;
      const double t = jump ? 0.05 * k : 75e-6 * k;
      const double climb = jump ? 3.0 : climb_start + 0.5 * t;
      const Grid grid = grid_at(21, 80.0 * (1.0 + 0.05 * t), climb, t);
      const UniformInflow predicted =
          model.uniform_inflow(grid.x, weights, grid.tangential, grid.vertical, climb,
                               memory.last.induced_velocity, kept);
      const UniformInflow plain = model.uniform_inflow(
          grid.x, weights, grid.tangential, grid.vertical, climb, 0.0, {plain_loads, plain_by});
      SCOPED_TRACE("N_b = " + std::to_string(blades) + ", climb " + std::to_string(climb) +
                   " m/s, evaluation " + std::to_string(k));
      EXPECT_NEAR(predicted.induced_velocity, plain.induced_velocity, 2e-12);
      EXPECT_NEAR(predicted.thrust, plain.thrust, 1e-11 * std::abs(plain.thrust));
      double largest = 0.0;
      for (const SectionLoads& l : plain_loads) {
        largest = std::max({largest, std::abs(l.lift), std::abs(l.drag)});
      }
      for (std::size_t g = 0; g < size; ++g) {  // v_i within 1e-12 m/s: loads within ~1e-12
        EXPECT_NEAR(loads[g].lift, plain_loads[g].lift, 1e-10 * largest);
        EXPECT_NEAR(loads[g].drag, plain_loads[g].drag, 1e-10 * largest);
        EXPECT_NEAR(loads[g].normal, plain_loads[g].normal, 1e-10 * largest);
      }
      if (k > 0 && !jump && (k - 1) % 20 != 19) {
        ++small_steps;
        one_pass += predicted.passes == 1;
      }
    }
    EXPECT_GE(one_pass, small_steps - 2) << "of " << small_steps;
  }
}

// Stations the vectorized loops leave to the one-station path: a descent through the
// vortex-ring state (V_c < 0), a fast climb where inboard stations push down, a rotor turning
// so slowly that the root's U_t is negative (the beam's flap speed exceeds (r + x)Ω), and a
// jump in the state far beyond what one Newton step from the prediction covers.
TEST(GridLoads, StationsOutsideTheVectorizedLoopsGiveTheSameLoads) {
  for (const InflowKind inflow : {InflowKind::none, InflowKind::bem}) {
    expect_grid_matches_stations({inflow, 1, 0.0, true, 21}, 80.0, -1.5, 0.0);
    expect_grid_matches_stations({inflow, 3, 10.0 * kDegree, true, 21}, 80.0, 9.0, 0.0);
    expect_grid_matches_stations({inflow, 1, 0.0, true, 21}, 0.2, 0.1, 0.0);
  }
}

// A speed that is not finite is refused by the grid as by the station, with the same message.
TEST(GridLoads, RefuseWhatTheOneStationPathRefuses) {
  for (const InflowKind inflow : {InflowKind::none, InflowKind::bem}) {
    const auto blade = make_model({inflow, 1, 0.0, true, 9});
    const BladeElementAerodynamics& model = *blade;
    Grid grid = grid_at(9, 80.0, 0.2, 0.0);
    grid.vertical[5] = std::numeric_limits<double>::quiet_NaN();
    std::vector<InflowStart> starts(9);
    std::vector<SectionLoads> loads(9);
    std::string grid_message, station_message;
    try {
      model.loads_on_grid(grid.x, grid.tangential, grid.vertical, 0.0, starts, loads);
    } catch (const std::exception& error) {
      grid_message = error.what();
    }
    try {
      InflowStart start;
      model.station_loads(grid.x[5], grid.tangential[5], grid.vertical[5], start);
    } catch (const std::exception& error) {
      station_message = error.what();
    }
    EXPECT_FALSE(station_message.empty()) << to_string(inflow);
    EXPECT_EQ(grid_message, station_message) << to_string(inflow);
  }
}

// The beam's view (aerodynamic_model.hpp): the model built by the factory for each inflow
// kind, evaluated through grid_loads and grid_load_derivatives with its own workspace, gives
// along a trajectory the blade element's own answers: no inflow and BEMT its loads_on_grid
// (each from its own warm starts), uniform inflow the solve of uniform_inflow from v_i = 0 and
// the loads at that v_i; the partials are the one-station ones at U_p + v_i (cold-started).
TEST(AeroInterface, GridLoadsOfEachInflowAreTheBladeElementsOwn) {
  const AeroRotor rotor{1.2, 0.025, 8.0 * kDegree, kHubRadius, kLength};
  const auto polar = std::make_shared<LinearPolar>(5.73, -1.0 * kDegree, 0.01, 0.002, 1.0);
  constexpr int kSize = 21;
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(kSize, kLength / (kSize - 1));
  weights[0] = weights[kSize - 1] = 0.5 * kLength / (kSize - 1);
  for (const InflowKind inflow : kInflowKinds) {
    SCOPED_TRACE(to_string(inflow));
    BladeElementOptions options;
    options.inflow = inflow;
    options.num_blades = 3;
    options.twist = -8.0 * kDegree;
    const std::unique_ptr<AerodynamicModel> model =
        make_aerodynamic_model(AerodynamicsKind::blade_element, rotor, options, polar);
    const auto* blade = dynamic_cast<const BladeElementAerodynamics*>(model.get());
    ASSERT_NE(blade, nullptr);
    EXPECT_EQ(model->has_uniform_inflow(), inflow == InflowKind::uniform);
    EXPECT_EQ(model->num_blades(), 3);
    const std::unique_ptr<AeroWorkspace> workspace = model->make_workspace(kSize);
    std::vector<SectionLoads> loads(kSize), expected(kSize);
    std::vector<SectionLoadDerivatives> derivatives(kSize);
    std::vector<InflowStart> starts(kSize);
    for (int k = 0; k < 25; ++k) {
      SCOPED_TRACE("evaluation " + std::to_string(k));
      const double t = k < 20 ? 75e-6 * k : 0.01 * k;
      const double climb = 0.2 + 0.5 * t;
      const Grid grid = grid_at(kSize, 80.0 * (1.0 + 0.05 * t), climb, t);
      const GridSpeeds speeds{grid.x, weights, grid.tangential, grid.vertical, climb};
      const UniformInflow answer = model->grid_loads(speeds, *workspace, loads);
      double induced = 0.0;
      if (inflow == InflowKind::uniform) {
        const UniformInflow plain =
            blade->uniform_inflow(grid.x, weights, grid.tangential, grid.vertical, climb, 0.0);
        EXPECT_NEAR(answer.induced_velocity, plain.induced_velocity, 2e-12);
        EXPECT_NEAR(answer.thrust, plain.thrust, 1e-11 * std::abs(plain.thrust));
        EXPECT_GT(answer.induced_velocity, 0.0);  // climbing with upward thrust
        induced = plain.induced_velocity;
      } else {
        EXPECT_EQ(answer.induced_velocity, 0.0);
        EXPECT_EQ(answer.by_thrust, 0.0);
      }
      blade->loads_on_grid(grid.x, grid.tangential, grid.vertical, induced, starts, expected);
      double largest = 0.0;
      for (const SectionLoads& l : expected) {
        largest = std::max({largest, std::abs(l.lift), std::abs(l.drag)});
      }
      ASSERT_GT(largest, 0.0);
      for (std::size_t g = 0; g < expected.size(); ++g) {
        EXPECT_NEAR(loads[g].lift, expected[g].lift, 1e-10 * largest) << g;
        EXPECT_NEAR(loads[g].drag, expected[g].drag, 1e-10 * largest) << g;
        EXPECT_NEAR(loads[g].normal, expected[g].normal, 1e-10 * largest) << g;
      }
      model->grid_load_derivatives(speeds, answer.induced_velocity, *workspace, derivatives);
      // Against the cold-started one-station partials, to the grid's largest (the solves end
      // within 1e-13 rad of φ; at the tip, F → 0, a station's own partials are tiny).
      std::vector<SectionLoadDerivatives> cold(derivatives.size());
      double largest_rate = 0.0;
      for (std::size_t g = 0; g < cold.size(); ++g) {
        const auto i = static_cast<Eigen::Index>(g);
        cold[g] = model->load_derivatives(grid.x[i], grid.tangential[i],
                                          grid.vertical[i] + answer.induced_velocity);
        largest_rate = std::max({largest_rate, std::abs(cold[g].by_tangential_speed.lift),
                                 std::abs(cold[g].by_vertical_speed.lift),
                                 std::abs(cold[g].by_vertical_speed.normal)});
      }
      ASSERT_GT(largest_rate, 0.0);
      for (std::size_t g = 0; g < cold.size(); ++g) {
        EXPECT_NEAR(derivatives[g].by_tangential_speed.lift, cold[g].by_tangential_speed.lift,
                    1e-9 * largest_rate)
            << g;
        EXPECT_NEAR(derivatives[g].by_vertical_speed.lift, cold[g].by_vertical_speed.lift,
                    1e-9 * largest_rate)
            << g;
        EXPECT_NEAR(derivatives[g].by_vertical_speed.normal, cold[g].by_vertical_speed.normal,
                    1e-9 * largest_rate)
            << g;
        EXPECT_NEAR(derivatives[g].by_tangential_speed.drag, cold[g].by_tangential_speed.drag,
                    1e-9 * largest_rate)
            << g;
      }
    }
  }
}

// The flat plate through the same interface: every station on its own, exactly its loads()
// and load_derivatives() (the latter at U_p + v_i), and no inflow.
TEST(AeroInterface, FlatPlateGridIsItsStations) {
  const FlatPlateAerodynamics model(1.2, 0.025, 5.0 * kDegree);
  EXPECT_FALSE(model.has_uniform_inflow());
  const Grid grid = grid_at(9, 80.0, 0.2, 0.01);
  const Eigen::VectorXd weights = Eigen::VectorXd::Constant(9, kLength / 8.0);
  const auto workspace = model.make_workspace(9);
  std::vector<SectionLoads> loads(9);
  std::vector<SectionLoadDerivatives> derivatives(9);
  const GridSpeeds speeds{grid.x, weights, grid.tangential, grid.vertical, 0.2};
  EXPECT_EQ(model.grid_loads(speeds, *workspace, loads).induced_velocity, 0.0);
  model.grid_load_derivatives(speeds, 0.3, *workspace, derivatives);
  for (Eigen::Index g = 0; g < 9; ++g) {
    const auto k = static_cast<std::size_t>(g);
    const SectionLoads l = model.loads(grid.x[g], grid.tangential[g], grid.vertical[g]);
    const SectionLoadDerivatives d =
        model.load_derivatives(grid.x[g], grid.tangential[g], grid.vertical[g] + 0.3);
    EXPECT_EQ(loads[k].lift, l.lift);
    EXPECT_EQ(loads[k].normal, l.normal);
    EXPECT_EQ(derivatives[k].by_vertical_speed.lift, d.by_vertical_speed.lift);
    EXPECT_EQ(derivatives[k].by_tangential_speed.drag, d.by_tangential_speed.drag);
    // (D15): ∂ℓ/∂U_p = ρ c C_L U_p with C_L = 2π α.
    EXPECT_NEAR(d.by_vertical_speed.lift,
                1.2 * 0.025 * 2.0 * std::numbers::pi * 5.0 * kDegree * (grid.vertical[g] + 0.3),
                1e-14);
  }
}

// A workspace is its model's, for its grid size: another model's (even of the same kind), or
// one of another size, is refused before anything is written.
TEST(AeroInterface, RefusesAForeignOrMissizedWorkspace) {
  const AeroRotor rotor{1.2, 0.025, 8.0 * kDegree, kHubRadius, kLength};
  for (const InflowKind inflow : kInflowKinds) {
    BladeElementOptions options;
    options.inflow = inflow;
    const auto model = make_aerodynamic_model(AerodynamicsKind::blade_element, rotor, options);
    const auto other = make_aerodynamic_model(AerodynamicsKind::blade_element, rotor, options);
    const Grid grid = grid_at(9, 80.0, 0.2, 0.0);
    const Eigen::VectorXd weights = Eigen::VectorXd::Constant(9, kLength / 8.0);
    const GridSpeeds speeds{grid.x, weights, grid.tangential, grid.vertical, 0.2};
    std::vector<SectionLoads> loads(9);
    std::vector<SectionLoadDerivatives> derivatives(9);
    const auto foreign = other->make_workspace(9);
    const auto small = model->make_workspace(7);
    EXPECT_THROW(model->grid_loads(speeds, *foreign, loads), std::invalid_argument);
    EXPECT_THROW(model->grid_loads(speeds, *small, loads), std::invalid_argument);
    EXPECT_THROW(model->grid_load_derivatives(speeds, 0.0, *foreign, derivatives),
                 std::invalid_argument);
    const auto own = model->make_workspace(9);
    EXPECT_NO_THROW(model->grid_loads(speeds, *own, loads)) << to_string(inflow);
    std::vector<SectionLoads> short_loads(8);
    EXPECT_THROW(model->grid_loads(speeds, *own, short_loads), std::invalid_argument);
  }
}

}  // namespace
}  // namespace rotorbeam
