# eva_common: errors, atomic files, text and YAML fields, statistics.
eva_add_layer(common
  SOURCES atomic_file.cc mapped_file.cc rgb_image.cc shell_quote.cc statistics.cc text_fields.cc
          yaml_fields.cc
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp
  PRIVATE_DEPS PNG::PNG)
