// ReadLog: a flight log read for a use case, with what a user needs to know
// about the read: the warnings (stamps repeated, samples PX4 left unset or
// marked invalid, the estimator's resets, nanosecond stamps, bad rows
// skipped), for the CLI to print on stderr and Python to raise as Python
// warnings, and one JSON object of what was read, the same in every result
// file that names a log (compare.json's "ref" and "est", replan.json's
// "log") and in Python's read_log metadata.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eva/log/trajectory_io.h"

namespace eva {

struct LogRead {
  Trajectory trajectory;
  TrajectoryReadSummary summary;
  std::vector<std::string> warnings;  // Sentences, naming the file.

  // {path, format, samples, duration_s, bad_rows, duplicate_stamps,
  // unset_samples, invalid_samples, estimator_resets, time_unit, velocity[,
  // topic, frame]}: the result files' object.
  nlohmann::json Json() const;
  // Json() and the reader's details: rows (rows or messages accepted),
  // message_type, bad_row_messages, nanosecond_stamps, velocity_source,
  // has_orientation (Python's read_log metadata).
  nlohmann::json DetailJson() const;
};

// ReadTrajectory (trajectory_io.h) and the warnings. Throws eva::Error as it.
LogRead ReadLog(const std::string& path, const TrajectoryReadOptions& options = {});

// PX4's estimator resets as JSON: [{t_s, axes, delta_m: [x, y, z] (null: not logged)}].
nlohmann::json EstimatorResetsJson(const std::vector<EstimatorReset>& resets);

}  // namespace eva
