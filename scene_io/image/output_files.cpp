#include "output_files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "hydra_core/base/error.h"
#include "hydra_core/base/interrupt.h"
#include "scene_io/image/image_files.h"

namespace fs = std::filesystem;

namespace hf {

namespace {

std::atomic<unsigned> gCounter{0};

void removeQuietly(const std::string& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

}  // namespace

OutputFiles::~OutputFiles() { discard(); }

void OutputFiles::discard() {
  for (const File& f : files_) {
    removeQuietly(f.tmp);
    interrupt::unregisterTempFile(f.slot);
  }
  files_.clear();
}

void OutputFiles::abandon() {
  discard();
  failed_ = true;
}

std::string OutputFiles::reserve(const std::string& path) {
  auto failHere = [&](const std::string& why) {
    abandon();
    fail(path + ": " + why);
  };
  if (path.empty()) failHere("empty output path");
  for (const File& f : files_)
    if (fs::path(f.target).lexically_normal() == fs::path(path).lexically_normal())
      failHere("written twice by the same command");
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) failHere("cannot replace the file: it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) failHere("cannot replace the file: not a regular file");
  fs::path p(path);
  fs::path dir = p.parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) failHere("folder '" + dir.string() + "' does not exist");
  fs::path tmp = dir / (p.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                        std::to_string(gCounter.fetch_add(1)) + p.extension().string());
  files_.push_back({path, tmp.string(), interrupt::registerTempFile(tmp.string())});
  return tmp.string();
}

void OutputFiles::addImage(const std::string& path, const Image& img, float gamma) {
  const std::string tmp = reserve(path);
  try {
    writeImageFile(tmp, path, img, gamma);
  } catch (const Error&) {
    abandon();
    throw;
  }
}

void OutputFiles::addBytes(const std::string& path, const std::string& bytes) {
  const std::string tmp = reserve(path);
  std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
  o.write(bytes.data(), std::streamsize(bytes.size()));
  o.close();
  if (!o) {
    std::string why = std::strerror(errno);
    abandon();
    fail(path + ": cannot write: " + why);
  }
}

void OutputFiles::addWith(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = reserve(path);
  try {
    write(tmp);
  } catch (...) {
    abandon();
    throw;
  }
  std::error_code ec;
  if (!fs::is_regular_file(tmp, ec)) {
    abandon();
    fail(path + ": the file was not written");
  }
}

std::vector<std::string> OutputFiles::commit() {
  if (failed_) fail("an output of this command could not be written; nothing was replaced");
  // Existing targets are kept as hard links (a copy where links are not possible) until every
  // rename has succeeded.
  struct Done {
    std::string target, backup;  // backup empty: the target did not exist
  };
  std::vector<Done> done;
  auto rollback = [&] {
    for (auto it = done.rbegin(); it != done.rend(); ++it) {
      std::error_code ec;
      if (it->backup.empty()) fs::remove(it->target, ec);
      else fs::rename(it->backup, it->target, ec);
    }
  };
  std::vector<std::string> targets;
  for (const File& f : files_) {
    std::error_code ec;
    std::string backup;
    if (fs::exists(f.target, ec)) {
      backup = f.tmp + ".old";
      if (::link(f.target.c_str(), backup.c_str()) != 0) {
        fs::copy_file(f.target, backup, fs::copy_options::overwrite_existing, ec);
        if (ec) {
          // abandon() clears files_ (f with it): the message is made first.
          const std::string msg = f.target + ": cannot keep a backup of the file while replacing it: " + ec.message();
          rollback();
          abandon();
          fail(msg);
        }
      }
    }
    fs::rename(f.tmp, f.target, ec);
    if (ec) {
      const std::string msg = f.target + ": cannot replace the file: " + ec.message();
      if (!backup.empty()) removeQuietly(backup);
      rollback();
      abandon();
      fail(msg);
    }
    done.push_back({f.target, backup});
    targets.push_back(f.target);
  }
  for (const Done& d : done)
    if (!d.backup.empty()) removeQuietly(d.backup);
  for (const File& f : files_) interrupt::unregisterTempFile(f.slot);
  files_.clear();
  return targets;
}

std::vector<std::string> writeExtraOutputs(const Film& film, const std::string& outPath,
                                           const ExtraOutputOptions& o) {
  OutputFiles files;
  for (const auto& [path, img] : film.extraOutputs(outPath, o)) files.addImage(path, img);
  return files.commit();
}

}  // namespace hf
