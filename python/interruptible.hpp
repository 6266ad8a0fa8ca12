#pragma once
// Long work (a run, a batch) from Python: it runs on a thread of its own without the GIL, so
// other Python threads go on; the calling thread waits and looks at Python's signals every
// 50 ms. Ctrl-C there raises the work's stop flag, waits for the work to end at its next cycle
// and raises KeyboardInterrupt: the work's outputs were never committed (lang/output_file.hpp).
#include <atomic>
#include <functional>

namespace sbs::py {

/// Runs `work` (with the GIL held on entry) as above; `stop` is the flag the work watches.
/// Rethrows what `work` threw; throws pybind11::error_already_set (KeyboardInterrupt, or what
/// a signal handler raised) when a signal ended it.
void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop);

}  // namespace sbs::py
