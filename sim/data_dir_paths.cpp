// The folders compiled into sbs (sim/data_dir.cpp), alone in this small file so that another
// checkout's build shares the compiler cache for the rest. Each path follows a mark and is read
// only through these names, so a test can make a copy of sbs whose clone is gone by overwriting
// the bytes after the mark (tests/install_data_dir_test.cpp).
namespace sbs::sim::built_in_paths {
extern const char clone_dir[];
extern const char configured_share[];
const char clone_dir[] = "sbs-clone-dir=" SBS_CLONE_DIR;
const char configured_share[] = "sbs-configured-share=" SBS_INSTALL_DATADIR;
}  // namespace sbs::sim::built_in_paths
