// time_series: the standalone run's output, a CSV file that plots and the ground tools
// read (pandas.read_csv(path, comment="#"), numpy.genfromtxt(path, names=True, comments="#",
// delimiter=",")). Layout:
//   # pixelrig plant_run: scenario <name> (<file>), mission <m>, seed <s>, step <dt> s
//   # columns carry their units in their names: _s, _m, _m_s, _rad_s, _t, _w, _kg, _n, _n_m, _a
//   time_s,step,position_eci_x_m,...
//   0,0,6995137.0000000009,...
// Numbers are written with 17 significant digits (every double round-trips exactly) and no
// locale, so the same run gives the same bytes. An absent value (a sensor not sampled at
// that row) is an empty field.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "plant/plant.hpp"

namespace pixelrig::standalone {

//! latest with every reading present in r replacing its own (sensors run at their own rates;
//! a row carries each one's most recent sample).
void keep_latest(plant::SensorReadings& latest, const plant::SensorReadings& r);

class TimeSeriesWriter {
 public:
  //! Opens (truncates) path; throws std::runtime_error naming it if that fails.
  TimeSeriesWriter(const std::string& path, const plant::Plant& plant,
                   const std::vector<std::string>& extra_columns);
  ~TimeSeriesWriter();
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  //! One row: the truth of the plant's current step, the latest sensor readings, the
  //! controller's values.
  void write(const plant::Plant& plant, const plant::SensorReadings& latest,
             const std::vector<double>& extra_values);
  std::size_t rows() const { return rows_; }

 private:
  void number(double v);
  void empty();
  void end_row();

  std::FILE* file_;
  std::string path_;
  std::string line_;
  std::size_t rows_ = 0;
  bool cup_ = false;
  bool gyro_ = false;
  bool vat_ = false;
  bool dups_ = false;
  bool hall_ = false;
  bool magnetorquer_ = false;
  bool battery_ = false;
};

}  // namespace pixelrig::standalone
