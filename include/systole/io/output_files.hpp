// The outputs of one command as a transaction: every output is checked before
// any work (extension, folder, not an input, not another output), written to
// a temporary file beside its target, and all are renamed into place
// together at the end. Interrupted by SIGINT or SIGTERM, the temporaries are
// removed; only a killed process (SIGKILL, power loss) can leave a file named
// `TARGET.tmp-` plus six random characters behind.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace systole::io {

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  /// Removes the temporaries of a transaction that was not committed.
  ~OutputFiles();

  /// Records a file the command reads: no output may resolve to it (same
  /// device and inode, through symlinks and hard links). Specs that name no
  /// existing file (builtin:…) are ignored.
  void protect_input(const std::string& path);

  /// Checks an output before any work and reserves it. `option` names it in
  /// messages ("-o", "--png"); `extensions` lists the accepted lower-case
  /// extensions. Throws UsageError (exit 2) when the extension is not
  /// accepted or the file is an input or another output of this command,
  /// IoError (exit 3) when it cannot be created (no folder, not writable, a
  /// directory). An empty path is no output and is ignored.
  void declare(const std::string& path, std::string_view option, const std::vector<std::string>& extensions);

  /// Writes `content` to a temporary file beside the declared output (beside
  /// the target of a symlink, which is replaced; the link stays). Nothing is
  /// visible under the output's name until commit().
  void stage(const std::string& path, const std::string& content);

  /// Renames every staged file into place, with SIGINT and SIGTERM held back
  /// meanwhile so the set is replaced as a whole.
  void commit();

  /// Whether `path` was declared.
  bool declared(const std::string& path) const;

 private:
  struct Entry {
    std::string path;       // as the user spelled it
    std::string target;     // the file finally written (symlinks resolved)
    std::string temporary;  // staged content, "" until stage() and after commit()
    int slot = -1;          // its slot in the signal handler's list
  };
  struct Identity {
    unsigned long long device = 0, inode = 0;
    std::string name;  // "" for an existing file; the base name in a folder otherwise
    bool operator==(const Identity&) const = default;
  };
  std::vector<Entry> entries_;
  std::vector<std::pair<Identity, std::string>> inputs_;
  std::vector<Identity> output_ids_;
};

/// Removes every staged temporary of this process now (async-signal-safe),
/// for a process about to end abnormally.
void remove_temporaries_now() noexcept;

/// The file a path finally names: symlinks followed (also a dangling last
/// link, whose target may not exist yet). Throws IoError on a loop.
std::string resolve_symlinks(const std::string& path);

}  // namespace systole::io
