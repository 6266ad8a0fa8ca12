#include "interruptible.hpp"

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace sbs::py {

void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop) {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  bool signalled = false;
  {
    pybind11::gil_scoped_release no_gil;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(m);
      done = true;
      cv.notify_all();
    });
    for (;;) {
      std::unique_lock lock(m);
      if (cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) break;
      lock.unlock();
      pybind11::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // a handler raised (KeyboardInterrupt): stop the work
        signalled = true;
        stop.store(true);
        break;
      }
    }
    worker.join();
  }
  if (signalled) throw pybind11::error_already_set();
  if (error) std::rethrow_exception(error);
}

}  // namespace sbs::py
