#pragma once
// An external program (ffmpeg, gnuplot) run as a checked child: started without a shell (its
// arguments are never parsed as commands), in its own process group (a terminal's Ctrl-C
// reaches clampsim, which decides), with its standard error kept for the message. Writes to a
// child that has died fail with a message instead of ending clampsim by SIGPIPE.
#include <sys/types.h>

#include <string>
#include <vector>

namespace clampsim {

// Whether `program` is found on PATH.
bool ProgramOnPath(const std::string& program);

class ChildProcess {
 public:
  // Starts `argv` (argv[0] is looked up on PATH). With `pipe_stdin`, Write() feeds its standard
  // input; else it reads /dev/null. `what` names the job in messages ("sim:video 'out.mp4'").
  ChildProcess(const std::vector<std::string>& argv, bool pipe_stdin, const std::string& what);
  ~ChildProcess();  // a child still running is killed and reaped
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Writes all of `data` to the child's standard input; false when the child has gone (its
  // message is then Wait()'s).
  bool Write(const void* data, size_t size);
  // Closes the standard input and waits. Returns "" when the program exited with status 0,
  // else "<program> <how it ended>: <the end of its standard error>".
  std::string Wait();
  void Kill();  // SIGKILL to the child's group; Wait() still reaps it
  pid_t pid() const { return pid_; }

 private:
  std::string program_, what_, stderr_path_;
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  bool waited_ = false;
};

}  // namespace clampsim
