#include "reports/gnuplot.h"

#include <cerrno>
#include <cstring>
#include <string>
#include <tuple>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/errors.h"

extern char** environ;

namespace tricert::reports {

namespace {

struct Pipe {
  int fd[2]{-1, -1};
  ~Pipe() {
    for (int f : fd) {
      if (f >= 0) ::close(f);
    }
  }
  void Close(int i) {
    if (fd[i] >= 0) ::close(fd[i]);
    fd[i] = -1;
  }
};

[[noreturn]] void Fail(std::string_view plot, const std::string& what) {
  throw IoError("plot '" + std::string(plot) + "': " + what);
}

}  // namespace

std::string GnuplotQuote(std::string_view text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string RunGnuplot(std::string_view script, std::string_view plot) {
  Pipe in, out, err;
  if (::pipe2(in.fd, O_CLOEXEC) != 0 || ::pipe2(out.fd, O_CLOEXEC) != 0 || ::pipe2(err.fd, O_CLOEXEC) != 0) {
    Fail(plot, std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in.fd[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out.fd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err.fd[1], 2);
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, nullptr};
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) Fail(plot, std::string("cannot start gnuplot (install gnuplot-nox: tools/setup-debian.sh): ") + std::strerror(rc));
  in.Close(0);
  out.Close(1);
  err.Close(1);
  // The script, the image and the messages through one poll loop (no pipe can fill up).
  std::string image, messages;
  std::size_t written = 0;
  ::fcntl(in.fd[1], F_SETFL, O_NONBLOCK);
  while (out.fd[0] >= 0 || err.fd[0] >= 0) {
    pollfd fds[3];
    int n = 0;
    int iw = -1, io = -1, ie = -1;
    if (in.fd[1] >= 0) fds[iw = n++] = {in.fd[1], POLLOUT, 0};
    if (out.fd[0] >= 0) fds[io = n++] = {out.fd[0], POLLIN, 0};
    if (err.fd[0] >= 0) fds[ie = n++] = {err.fd[0], POLLIN, 0};
    if (::poll(fds, static_cast<nfds_t>(n), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (iw >= 0 && (fds[iw].revents & (POLLOUT | POLLERR | POLLHUP)) != 0) {
      const ssize_t k = ::write(in.fd[1], script.data() + written, script.size() - written);
      if (k > 0) written += static_cast<std::size_t>(k);
      if (k < 0 && errno != EAGAIN && errno != EINTR) written = script.size();
      if (written == script.size()) in.Close(1);
    }
    char buf[65536];
    for (auto [idx, p, dst] : {std::tuple{io, &out, &image}, std::tuple{ie, &err, &messages}}) {
      if (idx < 0 || (fds[idx].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t k = ::read(p->fd[0], buf, sizeof buf);
      if (k > 0) {
        dst->append(buf, static_cast<std::size_t>(k));
      } else if (k == 0 || (errno != EINTR && errno != EAGAIN)) {
        p->Close(0);
      }
    }
  }
  in.Close(1);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  while (!messages.empty() && (messages.back() == '\n' || messages.back() == ' ')) messages.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    Fail(plot, "gnuplot " + (WIFEXITED(status) ? "exited with " + std::to_string(WEXITSTATUS(status)) : std::string("was killed")) +
                   (messages.empty() ? std::string() : ": " + messages));
  }
  if (!messages.empty()) Fail(plot, "gnuplot: " + messages);
  if (image.empty()) Fail(plot, "gnuplot wrote no image");
  return image;
}

}  // namespace tricert::reports
