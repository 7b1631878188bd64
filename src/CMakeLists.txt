# hpn: the core library -- data model, dataset IO, checks, RNG, reports.
add_library(hpn
  atomic_file.cc
  csv_dataset_io.cc
  dataset.cc
  dataset_io.cc
  episode_stream.cc
  error.cc
  hdf5_dataset_io.cc
  hdf5_observations.cc
  hdf5_read_guard.cc
  hdf5_writing.cc
  job_ranks.cc
  metadata_json.cc
  png_image.cc
  points_csv.cc
  progress.cc
  report.cc
  rng.cc
  robomimic_import.cc
  robomimic_layout.cc
  split.cc
  statistics.cc
  strict_json.cc
  temporary_files.cc
  threads.cc
)
add_library(hpn::core ALIAS hpn)
target_include_directories(hpn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# hpn is built with -march=native, under which Eigen aligns heap blocks to 64 bytes;
# a consumer built without it would free them as 16-byte blocks (heap corruption).
# Fixing the alignment in the interface keeps every side of the ABI the same. Debian's
# libceres is built with 16-byte alignment: never let an Eigen container allocated inside
# libceres be freed by hpn or the reverse (ceres::GradientChecker's ProbeResults does);
# hpn hands Ceres plain double arrays only.
target_compile_definitions(hpn PUBLIC EIGEN_MAX_ALIGN_BYTES=64)
target_link_libraries(hpn
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 PNG::PNG Boost::headers TBB::tbb $<BUILD_INTERFACE:hpn_compile_options>)
hpn_precompile_headers(hpn)
