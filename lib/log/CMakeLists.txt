# eva_log: trajectories and the log formats.
eva_add_layer(log
  SOURCES trajectory.cc trajectory_differentiator.cc row_validator.cc trajectory_io.cc
          log_format_table.cc log_info_json.cc
          # Text logs.
          text_rows.cc csv_dialect.cc tum_format.cc euroc_format.cc eva_csv_format.cc
          motive_format.cc rostopic_csv_format.cc
          # The containers' bytes: decompression, CRCs, temporary copies (mapped files: common).
          decompression.cc crc32.cc temporary_file.cc
          # Messages and the binary formats.
          pose_messages.cc cdr.cc px4_frames.cc rosbag_file.cc rosbag_format.cc mcap.cc
          mcap_format.cc ros2_bag.cc ros2_sqlite_storage.cc ros2_mcap_storage.cc ulog.cc
          ulog_format.cc
  LAYERS common
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS eva_rosbag SQLite::SQLite3 PkgConfig::LZ4 PkgConfig::ZSTD ZLIB::ZLIB)
