# eva_log: trajectories and the log formats.
eva_add_layer(log
  SOURCES trajectory.cc trajectory_differentiator.cc row_validator.cc
          text_rows.cc csv_dialect.cc tum_format.cc euroc_format.cc eva_csv_format.cc
          rosbag_format.cc rosbag_file.cc temporary_file.cc mapped_file.cc zstd_decompression.cc pose_messages.cc cdr.cc mcap.cc mcap_format.cc motive_format.cc rostopic_csv_format.cc
          ros2_bag.cc ulog.cc ulog_format.cc px4_frames.cc log_format_table.cc
          trajectory_io.cc log_info_json.cc
  LAYERS common
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS eva_rosbag SQLite::SQLite3 PkgConfig::LZ4 PkgConfig::ZSTD ZLIB::ZLIB)
