#include "systole/io/output_files.hpp"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "systole/errors.hpp"
#include "systole/io/input.hpp"
#include "systole/io/writers.hpp"

namespace systole::io {

namespace {
constexpr int kSlots = 64;
char g_temporaries[kSlots][PATH_MAX];
std::atomic<bool> g_used[kSlots];
}  // namespace

void remove_temporaries_now() noexcept {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load()) ::unlink(g_temporaries[i]);
}

namespace {

// Temporaries alive in this process, for the signal handler. Fixed slots of
// plain chars: a handler may only call async-signal-safe functions (unlink).
std::atomic<bool> g_handlers_installed{false};

extern "C" void remove_temporaries_and_reraise(int sig) {
  remove_temporaries_now();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_handlers() {
  if (g_handlers_installed.exchange(true)) return;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // e.g. under nohup: keep ignoring
    struct sigaction sa {};
    sa.sa_handler = remove_temporaries_and_reraise;
    ::sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

int register_temporary(const std::string& name) {
  install_handlers();
  if (name.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i].load()) continue;
    std::memcpy(g_temporaries[i], name.c_str(), name.size() + 1);
    g_used[i].store(true);
    return i;
  }
  return -1;  // more than kSlots at once: still removed on errors, not on signals
}

void forget_temporary(int slot) {
  if (slot >= 0) g_used[slot].store(false);
}

// Writes `content` to a new temporary file beside `target`; returns its name.
std::string write_temporary(const std::string& target, const std::string& content, int& slot) {
  std::string tmpl = target + ".tmp-" + std::string(6, 'X');  // mkstemp replaces the six X
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = mkstemp(name.data());
  if (fd < 0) throw IoError(target + ": cannot create a temporary file next to it: " + std::strerror(errno));
  std::string temporary(name.data());
  slot = register_temporary(temporary);
  // mkstemp creates 0600; give the file the mode a plain open() would.
  mode_t um = ::umask(0);
  ::umask(um);
  ::fchmod(fd, 0666 & ~um);
  size_t done = 0;
  auto fail = [&](const std::string& why) {
    ::close(fd);
    ::unlink(temporary.c_str());
    forget_temporary(slot);
    throw IoError(target + ": " + why);
  };
  while (done < content.size()) {
    ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(std::string("write failed: ") + std::strerror(errno));
    done += static_cast<size_t>(w);
  }
  if (::fsync(fd) != 0) fail(std::string("could not finish writing: ") + std::strerror(errno));
  if (::close(fd) != 0) {
    ::unlink(temporary.c_str());
    forget_temporary(slot);
    throw IoError(target + ": could not finish writing");
  }
  return temporary;
}

std::string folder_of(const std::string& path) {
  auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string quoted_list(const std::vector<std::string>& extensions) {
  std::string s;
  for (size_t i = 0; i < extensions.size(); ++i) s += (i ? (i + 1 == extensions.size() ? " or ." : ", .") : ".") + extensions[i];
  return s;
}

}  // namespace

std::string resolve_symlinks(const std::string& path) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    char buf[PATH_MAX];
    ssize_t n = ::readlink(p.c_str(), buf, sizeof buf - 1);
    if (n < 0) return p;
    std::string link(buf, static_cast<size_t>(n));
    p = link.front() == '/' ? link : folder_of(p) + "/" + link;
  }
  throw IoError(path + ": too many levels of symbolic links");
}

OutputFiles::~OutputFiles() {
  for (auto& e : entries_) {
    if (e.temporary.empty()) continue;
    ::unlink(e.temporary.c_str());
    forget_temporary(e.slot);
  }
}

void OutputFiles::protect_input(const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return;
  inputs_.push_back({Identity{static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino), ""}, path});
}

void OutputFiles::declare(const std::string& path, std::string_view option, const std::vector<std::string>& extensions) {
  if (path.empty()) return;
  const std::string opt(option);
  const std::string ext = extension(path);
  if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end())
    throw UsageError(path + ": " + opt + " writes " + quoted_list(extensions) + " files" +
                     (ext.empty() ? " (the name has no extension)" : ", not ." + ext));
  const std::string target = resolve_symlinks(path);
  Identity id;
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw IoError(path + ": " + opt + " names a directory");
    if (::access(target.c_str(), W_OK) != 0) throw IoError(path + ": " + opt + " cannot replace a read-only file");
    id = {static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino), ""};
  } else {
    const std::string folder = folder_of(target);
    struct stat fs {};
    if (::stat(folder.c_str(), &fs) != 0 || !S_ISDIR(fs.st_mode))
      throw IoError(path + ": " + opt + " cannot be written: the folder " + folder + " does not exist");
    id = {static_cast<unsigned long long>(fs.st_dev), static_cast<unsigned long long>(fs.st_ino), base_of(target)};
  }
  if (::access(folder_of(target).c_str(), W_OK | X_OK) != 0)
    throw IoError(path + ": " + opt + " cannot be written: the folder " + folder_of(target) + " is not writable");
  for (auto& [in, name] : inputs_)
    if (in == id) throw UsageError(path + ": " + opt + " is the input file " + name + "; refusing to overwrite it (nothing was written)");
  for (size_t i = 0; i < output_ids_.size(); ++i)
    if (output_ids_[i] == id)
      throw UsageError(path + ": " + opt + " is the same file as the output " + entries_[i].path + " (nothing was written)");
  entries_.push_back({path, target, ""});
  output_ids_.push_back(id);
}

bool OutputFiles::declared(const std::string& path) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == path; });
}

void OutputFiles::stage(const std::string& path, const std::string& content) {
  auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.path == path; });
  SYSTOLE_ASSERT(!(it == entries_.end()), "output " + path + " was staged without being declared");
  if (!it->temporary.empty()) {
    ::unlink(it->temporary.c_str());
    forget_temporary(it->slot);
    it->temporary.clear();
  }
  it->temporary = write_temporary(it->target, content, it->slot);
}

void OutputFiles::commit() {
  sigset_t hold, old;
  ::sigemptyset(&hold);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaddset(&hold, sig);
  ::sigprocmask(SIG_BLOCK, &hold, &old);
  std::string failure;
  for (auto& e : entries_) {
    if (e.temporary.empty()) continue;
    if (failure.empty() && std::rename(e.temporary.c_str(), e.target.c_str()) != 0)
      failure = e.path + ": cannot rename the temporary file into place: " + std::strerror(errno);
    if (failure.empty()) {  // renamed: nothing left to remove
      forget_temporary(e.slot);
      e.temporary.clear();
    }
  }
  ::sigprocmask(SIG_SETMASK, &old, nullptr);
  if (!failure.empty()) throw IoError(failure);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string target = resolve_symlinks(path);
  int slot = -1;
  std::string temporary = write_temporary(target, content, slot);
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    int err = errno;
    ::unlink(temporary.c_str());
    forget_temporary(slot);
    throw IoError(path + ": cannot rename the temporary file into place: " + std::strerror(err));
  }
  forget_temporary(slot);
}

}  // namespace systole::io
