#include "vigor/runtime/process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace vigor::runtime {

std::string ExitStatus::describe() const {
  if (exited) return "exit code " + std::to_string(code);
  return std::string("killed by signal ") + std::to_string(signal) + " (" + strsignal(signal) + ")";
}

ChildProcess::ChildProcess(ProcessSpec spec) {
  if (spec.argv.empty()) throw std::runtime_error("ChildProcess: empty argv");
  // Build everything the child needs before fork: only async-signal-safe calls after it.
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : spec.env) env[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : env) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<char*> argv;
  for (auto& a : spec.argv) argv.push_back(a.data());
  argv.push_back(nullptr);

  int out_pipe[2] = {-1, -1};
  if (spec.on_line && pipe2(out_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  }
  int in_pipe[2] = {-1, -1};
  if (spec.pipe_stdin && pipe2(in_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  }
  int exec_error_pipe[2];
  if (pipe2(exec_error_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  }

  // The highest descriptor the child may have inherited, read before fork (getrlimit is not
  // async-signal-safe by contract).
  rlimit files{};
  const int max_fd = getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur != RLIM_INFINITY
                         ? static_cast<int>(std::min<rlim_t>(files.rlim_cur, 1 << 20))
                         : 65536;

  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
  if (pid_ == 0) {
    // Signals blocked by StopSignal in the parent must not stay blocked in the child.
    sigset_t none;
    sigemptyset(&none);
    pthread_sigmask(SIG_SETMASK, &none, nullptr);
    setpgid(0, 0);  // own process group: a terminal's Ctrl-C goes to the launcher only
    if (spec.stop_with_parent) {
      // SIGTERM when the parent dies (a component stops as it does on Ctrl-C), and writes to
      // the dead parent's pipe fail with EPIPE instead of killing the child halfway through its
      // shutdown. A parent that died before prctl: stop now, the signal would never come.
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(128 + SIGTERM);
      struct sigaction ignore {};
      ignore.sa_handler = SIG_IGN;
      sigaction(SIGPIPE, &ignore, nullptr);
    }
    if (in_pipe[0] >= 0) dup2(in_pipe[0], STDIN_FILENO);
    if (out_pipe[1] >= 0) {
      dup2(out_pipe[1], STDOUT_FILENO);
      if (spec.capture_stderr) dup2(out_pipe[1], STDERR_FILENO);
    }
    // The child gets stdin, stdout and stderr only. Everything else the parent holds (a launcher's
    // DDS sockets on 7400/7410/7411, its /dev/shm/fastrtps_*_el port locks, which Fast DDS takes
    // as proof that the parent's ports are alive, other children's pipes) is closed at exec.
    // Marked close-on-exec rather than closed, so that exec_error_pipe still reports a failed exec.
    if (close_range(3, ~0U, CLOSE_RANGE_CLOEXEC) != 0) {
      for (int fd = 3; fd < max_fd; ++fd) fcntl(fd, F_SETFD, FD_CLOEXEC);
    }
    if (!spec.working_directory.empty() && chdir(spec.working_directory.c_str()) != 0) _exit(127);
    if (spec.realtime_priority > 0) {
      sched_param param{};
      param.sched_priority = spec.realtime_priority;
      if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
        // Only async-signal-safe calls between fork and exec: a fixed message.
        static const char kRefused[] =
            "warning: SCHED_FIFO refused (needs CAP_SYS_NICE or an rtprio limit): running with "
            "normal scheduling\n";
        ssize_t ignored = write(STDERR_FILENO, kRefused, sizeof kRefused - 1);
        (void)ignored;
      }
    }
    execvpe(argv[0], argv.data(), envp.data());
    const int err = errno;
    ssize_t ignored = write(exec_error_pipe[1], &err, sizeof err);
    (void)ignored;
    _exit(127);
  }
  close(exec_error_pipe[1]);
  int err = 0;
  const ssize_t n = read(exec_error_pipe[0], &err, sizeof err);
  close(exec_error_pipe[0]);
  if (n == sizeof err) {
    waitpid(pid_, nullptr, 0);
    if (out_pipe[0] >= 0) {
      close(out_pipe[0]);
      close(out_pipe[1]);
    }
    if (in_pipe[0] >= 0) {
      close(in_pipe[0]);
      close(in_pipe[1]);
    }
    throw std::runtime_error("cannot start '" + spec.argv[0] + "': " + strerror(err));
  }
  if (in_pipe[0] >= 0) {
    close(in_pipe[0]);
    stdin_fd_ = in_pipe[1];
  }
  if (out_pipe[0] >= 0) {
    close(out_pipe[1]);
    reader_ = std::thread([fd = out_pipe[0], on_line = spec.on_line, done = reader_done_] {
      std::string buffer;
      char chunk[4096];
      for (;;) {
        const ssize_t got = read(fd, chunk, sizeof chunk);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        buffer.append(chunk, static_cast<size_t>(got));
        for (size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
          on_line(buffer.substr(0, nl));
          buffer.erase(0, nl + 1);
        }
      }
      if (!buffer.empty()) on_line(buffer);
      close(fd);
      *done = true;
    });
  }
}

bool ChildProcess::write_stdin(const std::string& text) {
  std::size_t done = 0;
  while (stdin_fd_ >= 0 && done < text.size()) {
    const ssize_t n = ::write(stdin_fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return stdin_fd_ >= 0;
}

void ChildProcess::close_stdin() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
}

ChildProcess::~ChildProcess() {
  close_stdin();
  if (!poll()) {
    ::kill(pid_, SIGKILL);
    wait_for(std::chrono::milliseconds(5000));
  }
  if (reader_.joinable()) reader_.join();
}

std::optional<ExitStatus> ChildProcess::poll() {
  if (status_) return status_;
  int raw = 0;
  const pid_t r = waitpid(pid_, &raw, WNOHANG);
  if (r != pid_) return std::nullopt;
  ExitStatus s;
  if (WIFEXITED(raw)) {
    s.exited = true;
    s.code = WEXITSTATUS(raw);
  } else if (WIFSIGNALED(raw)) {
    s.signal = WTERMSIG(raw);
  }
  status_ = s;
  // Whoever sees the exit also sees every line the child wrote: give the reader the rest of the
  // pipe (it ends at once unless a grandchild still holds the pipe open).
  if (reader_.joinable()) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!*reader_done_ && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (*reader_done_) reader_.join();
  }
  return status_;
}

std::optional<ExitStatus> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (auto s = poll()) return s;
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void ChildProcess::send_signal(int sig) {
  if (!poll()) ::kill(pid_, sig);
}

ExitStatus ChildProcess::stop(std::chrono::milliseconds grace) {
  send_signal(SIGTERM);
  if (auto s = wait_for(grace)) return *s;
  send_signal(SIGKILL);
  return wait_for(std::chrono::milliseconds(5000)).value_or(ExitStatus{});
}

}  // namespace vigor::runtime
