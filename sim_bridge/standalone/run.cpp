// run: the standalone loop (sensors -> scripted commands / flight algorithms -> advance).
#include "run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "controller.hpp"
#include "plant/plant.hpp"
#include "time_series.hpp"

namespace pixelrig::standalone {
namespace {

void apply(const plant::ScriptedCommand& c, plant::Plant& plant, std::size_t index) {
  using Kind = plant::ScriptedCommand::Kind;
  const std::string where = plant.scenario().file + ": commands[" + std::to_string(index) + "]";
  auto missing = [&](const char* what) {
    throw plant::ConfigError(where + ": mission " + plant.mission() + " has no " + what);
  };
  switch (c.kind) {
    case Kind::vat_grid:
      if (!plant.vat()) missing("vat_grid");
      plant.vat()->command(c.quadrant, c.duration_s, plant.time_s());
      break;
    case Kind::dups_grid:
      if (!plant.dups()) missing("dups_grid");
      plant.command_dups(c.pixel, c.power_w, c.duration_s);
      break;
    case Kind::hall_thruster:
      if (!plant.hall()) missing("hall_thruster");
      plant.hall()->command(c.enable, c.power_w, c.duration_s, plant.time_s());
      break;
    case Kind::magnetorquer:
      if (!plant.magnetorquer()) missing("magnetorquer");
      plant.magnetorquer()->command(c.dipole_am2);
      break;
  }
}


}  // namespace

RunResult run(const plant::Scenario& scenario, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  plant::Plant plant(scenario, options.data_dir.empty() ? plant::default_data_dir() : options.data_dir);
  std::unique_ptr<Controller> controller = make_controller(scenario);
  std::unique_ptr<TimeSeriesWriter> out;
  if (!options.out_path.empty()) {
    out = std::make_unique<TimeSeriesWriter>(
        options.out_path, plant, controller ? controller->columns() : std::vector<std::string>{});
  }

  // Scripted commands in time order (stable: same-time commands in file order).
  std::vector<std::size_t> order(scenario.commands.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return scenario.commands[a].time_s < scenario.commands[b].time_s;
  });
  std::size_t next_command = 0;

  const auto rows_every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(scenario.output_interval_s / scenario.step_s)));
  const std::uint64_t total = scenario.step_count();
  plant::SensorReadings latest;
  auto next_progress = wall_start + std::chrono::duration<double>(options.progress_interval_wall_s);

  while (!plant.finished()) {
    const plant::SensorReadings readings = plant.sample_sensors();
    keep_latest(latest, readings);
    const double slack = plant.time_slack_s();
    while (next_command < order.size() &&
           scenario.commands[order[next_command]].time_s <= plant.time_s() + slack) {
      apply(scenario.commands[order[next_command]], plant, order[next_command]);
      ++next_command;
    }
    if (controller) controller->update(readings, plant);
    if (out && plant.step_index() % rows_every == 0) {
      out->write(plant, latest, controller ? controller->values() : std::vector<double>{});
    }
    plant.advance();

    if (options.progress && Clock::now() >= next_progress) {
      const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
      std::fprintf(options.progress, "plant_run: %s: %5.1f %% (t = %.1f of %.1f s, altitude %.1f km), %.0fx real time\n",
                   scenario.name.c_str(), 100.0 * static_cast<double>(plant.step_index()) / static_cast<double>(total),
                   plant.time_s(), scenario.duration_s, plant.environment().altitude_m / 1e3,
                   plant.time_s() / std::max(wall, 1e-9));
      std::fflush(options.progress);
      next_progress = Clock::now() + std::chrono::duration<double>(options.progress_interval_wall_s);
    }
  }
  if (out && plant.step_index() % rows_every == 0) {
    out->write(plant, latest, controller ? controller->values() : std::vector<double>{});
  }

  RunResult r;
  r.steps = plant.step_index();
  r.sim_time_s = plant.time_s();
  r.finish_reason = plant.finish_reason();
  r.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  r.rows = out ? out->rows() : 0;
  r.propellant_remaining_kg = plant.record().propellant_remaining_kg;
  r.altitude_m = plant.environment().altitude_m;
  return r;
}

}  // namespace pixelrig::standalone
