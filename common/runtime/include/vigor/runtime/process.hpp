#pragma once
// A child process started with fork/exec, for the launcher and for multi-process tests.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace vigor::runtime {

struct ProcessSpec {
  std::vector<std::string> argv;           // argv[0]: a path, or a name looked up in PATH
  std::map<std::string, std::string> env;  // added to (or replacing in) the parent's environment
  // Called with every line the child writes to stdout or stderr (on a reader thread). Empty:
  // the child inherits our stdout/stderr.
  std::function<void(const std::string& line)> on_line;
  std::string working_directory;
  // > 0: the child runs SCHED_FIFO at this priority (1-99), and every thread it creates inherits
  // it (Fast DDS's threads included). A control loop on a busy host is otherwise delayed by
  // tens of milliseconds now and then. If the system refuses (no CAP_SYS_NICE, or an RT limit),
  // the child says so on its stderr and runs with normal scheduling.
  int realtime_priority = 0;
  // With on_line set, false leaves the child's stderr on ours: on_line then sees stdout only,
  // as for a program whose stdout is data (JSON results) and whose stderr is its log.
  bool capture_stderr = true;
  // The child gets SIGTERM when the thread that started it ends (the launcher killed: its
  // components stop as on Ctrl-C rather than run unsupervised), and ignores SIGPIPE, so that
  // it is not killed halfway through that stop by a write to the dead parent's pipe. Start
  // such children from a thread that lives as long as they should (Linux's PR_SET_PDEATHSIG
  // follows the thread, not the process).
  bool stop_with_parent = false;
  // The child's stdin is a pipe that write_stdin() feeds (otherwise it inherits ours).
  bool pipe_stdin = false;
};

struct ExitStatus {
  bool exited = false;  // exited normally (then `code`), otherwise killed by `signal`
  int code = 0;
  int signal = 0;
  bool success() const { return exited && code == 0; }
  std::string describe() const;
};

class ChildProcess {
 public:
  explicit ChildProcess(ProcessSpec spec);  // starts it; throws std::runtime_error if exec fails
  ~ChildProcess();                          // SIGKILLs a child still running, reaps it
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  // Non-blocking; the exit status once the child has ended.
  std::optional<ExitStatus> poll();
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);
  void send_signal(int sig);
  // With ProcessSpec::pipe_stdin: writes to the child's stdin; false once it cannot (closed, or
  // the child is gone: SIGPIPE must be ignored by the caller for that to return).
  bool write_stdin(const std::string& text);
  void close_stdin();
  // SIGTERM, then SIGKILL after `grace`; returns the exit status.
  ExitStatus stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));

 private:
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  std::optional<ExitStatus> status_;
  std::thread reader_;
  std::shared_ptr<std::atomic<bool>> reader_done_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace vigor::runtime
