#include "clamp/obb_tree_cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

#include "common/atomic_file.h"
#include "common/error.h"

namespace clampsim::clamp {
namespace {

constexpr char kMagic[8] = {'C', 'S', 'O', 'B', 'B', 'T', 'R', 'E'};
constexpr char kForestMagic[8] = {'C', 'S', 'O', 'B', 'B', 'F', 'O', 'R'};
// Bump whenever the file layout or the build algorithm changes, so old files become stale.
constexpr std::uint32_t kFormatVersion = 3;  // 3: forests; four-lane checksum

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void Add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ULL;
    }
  }
  template <typename T>
  void Add(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    Add(&value, sizeof(T));
  }
};

// The body checksum: FNV-1a over 64-bit words in four interleaved lanes (the tail byte-wise),
// folded into one value. Four independent multiply chains run in parallel, so checking the
// tens of megabytes of a large forest costs a few milliseconds.
std::uint64_t CalcChecksum(const char* data, std::size_t n) {
  Fnv1a lanes[4];
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int l = 0; l < 4; ++l) {
      std::uint64_t word;
      std::memcpy(&word, data + i + 8 * l, 8);
      lanes[l].h ^= word;
      lanes[l].h *= 1099511628211ULL;
    }
  Fnv1a out;
  for (const Fnv1a& lane : lanes) out.Add(lane.h);
  out.Add(data + i, n - i);
  return out.h;
}

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void PutVector(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) Put(v[i]);
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  bool Get(T* value) {
    if (size_ - pos_ < sizeof(T)) return false;
    std::memcpy(value, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool GetVector(Eigen::Vector3d* v) {
    for (int i = 0; i < 3; ++i)
      if (!Get(&(*v)[i])) return false;
    return true;
  }
  // The next n bytes, or nullptr (and nothing consumed) if fewer remain.
  const char* Take(std::size_t n) {
    if (size_ - pos_ < n) return nullptr;
    const char* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  bool done() const { return pos_ == size_; }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

void PutParams(Writer* w, const ObbTreeParams& p) {
  w->Put(static_cast<std::int32_t>(p.depth));
  w->Put(p.r_fine);
  w->Put(p.r_coarse);
  w->Put(p.importance);
  w->Put(p.normal_gain);
  w->Put(static_cast<std::int32_t>(p.codebook_size));
  w->Put(static_cast<std::int32_t>(p.kmeans_iterations));
  w->Put(p.seed);
}

bool GetParams(Reader* r, ObbTreeParams* p) {
  std::int32_t depth, codebook, iterations;
  if (!r->Get(&depth) || !r->Get(&p->r_fine) || !r->Get(&p->r_coarse) ||
      !r->Get(&p->importance) || !r->Get(&p->normal_gain) || !r->Get(&codebook) ||
      !r->Get(&iterations) || !r->Get(&p->seed))
    return false;
  p->depth = depth;
  p->codebook_size = codebook;
  p->kmeans_iterations = iterations;
  return true;
}

void PutTree(Writer* body, const ObbTree& tree) {
  PutParams(body, tree.params);
  body->Put(static_cast<std::uint64_t>(tree.samples.size()));
  for (std::size_t i = 0; i < tree.samples.size(); ++i) {
    body->PutVector(tree.samples[i].p_MS);
    body->PutVector(tree.samples[i].n_M);
    body->Put(tree.sample_codes[i]);
  }
  body->Put(static_cast<std::uint32_t>(tree.levels.size()));
  for (const std::vector<ObbTreeNode>& level : tree.levels) {
    body->Put(static_cast<std::uint64_t>(level.size()));
    for (const ObbTreeNode& node : level) {
      body->PutVector(node.box.p_WBo);
      for (int i = 0; i < 9; ++i) body->Put(node.box.R_WB(i / 3, i % 3));
      body->PutVector(node.box.half);
      body->PutVector(node.p_MC);
      body->Put(static_cast<std::int32_t>(node.first_sample));
      body->Put(static_cast<std::int32_t>(node.sample_count));
      body->Put(static_cast<std::int32_t>(node.first_child));
      body->Put(static_cast<std::int32_t>(node.child_count));
    }
  }
}

// Reads one tree written by PutTree and checks its structure; false with *reason if the bytes
// are not a consistent tree.
bool GetTree(Reader* r, const std::string& context, ObbTree* tree, std::string* reason) {
  ObbTree t;
  std::uint64_t n_samples = 0;
  constexpr std::size_t kSampleBytes = 6 * sizeof(double) + sizeof(std::uint16_t);
  const char* block = nullptr;
  if (!GetParams(r, &t.params) || !r->Get(&n_samples) ||
      n_samples > r->remaining() / kSampleBytes ||
      (block = r->Take(n_samples * kSampleBytes)) == nullptr) {
    *reason = "corrupt sample block";
    return false;
  }
  // The block's size is checked once; each record is p (3 doubles), n (3 doubles), code.
  t.samples.reserve(n_samples);
  t.sample_codes.reserve(n_samples);
  for (std::uint64_t i = 0; i < n_samples; ++i, block += kSampleBytes) {
    SurfaceSample sample;
    std::uint16_t code = 0;
    std::memcpy(sample.p_MS.data(), block, 3 * sizeof(double));
    std::memcpy(sample.n_M.data(), block + 3 * sizeof(double), 3 * sizeof(double));
    std::memcpy(&code, block + 6 * sizeof(double), sizeof(code));
    t.samples.push_back(sample);
    t.sample_codes.push_back(code);
  }
  std::uint32_t n_levels = 0;
  if (!r->Get(&n_levels) || n_levels < 1 || n_levels > 32) {
    *reason = "corrupt level count";
    return false;
  }
  t.levels.resize(n_levels);
  for (std::vector<ObbTreeNode>& level : t.levels) {
    std::uint64_t n_nodes = 0;
    constexpr std::size_t kNodeBytes = 18 * sizeof(double) + 4 * sizeof(std::int32_t);
    if (!r->Get(&n_nodes) || n_nodes > r->remaining() / kNodeBytes) {
      *reason = "corrupt node block";
      return false;
    }
    level.resize(n_nodes);
    for (ObbTreeNode& node : level) {
      bool ok = r->GetVector(&node.box.p_WBo);
      for (int i = 0; i < 9 && ok; ++i) ok = r->Get(&node.box.R_WB(i / 3, i % 3));
      std::int32_t first_sample = 0, sample_count = 0, first_child = 0, child_count = 0;
      ok = ok && r->GetVector(&node.box.half) && r->GetVector(&node.p_MC) &&
           r->Get(&first_sample) && r->Get(&sample_count) && r->Get(&first_child) &&
           r->Get(&child_count);
      if (!ok) {
        *reason = "corrupt node block";
        return false;
      }
      node.first_sample = first_sample;
      node.sample_count = sample_count;
      node.first_child = first_child;
      node.child_count = child_count;
    }
  }
  try {
    CheckObbTreeStructure(t, context);
  } catch (const Error& e) {
    *reason = e.what();
    return false;
  }
  ComputeHistograms(&t);
  *tree = std::move(t);
  return true;
}

// A read-only memory map of a whole file: loading maps the page cache instead of copying the
// file into a zeroed buffer, which was most of the load time of the large forests.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return;
    struct stat st;
    if (::fstat(fd, &st) == 0) {
      size_ = static_cast<std::size_t>(st.st_size);
      if (size_ == 0) {
        opened_ = true;
      } else {
        void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) {
          data_ = static_cast<const char*>(p);
          opened_ = true;
        }
      }
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  bool opened() const { return opened_; }
  const char* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool opened_ = false;
};

// A cache file: magic, format version, key, body size, FNV-1a checksum of the body, body.
void WriteFramedFile(const char (&magic)[8], std::uint64_t key, const Writer& body,
                     const std::string& path) {
  const std::uint64_t checksum = CalcChecksum(body.bytes().data(), body.bytes().size());
  Writer head;
  for (char c : magic) head.Put(c);
  head.Put(kFormatVersion);
  head.Put(key);
  head.Put(static_cast<std::uint64_t>(body.bytes().size()));
  head.Put(checksum);

  std::error_code ec;
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
  // Unique per process: suite --jobs runs scripts that may build the same tree at once; each
  // writes its own temporary file and the renames replace the file atomically.
  const std::string temp = TemporaryPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(head.bytes().data(), static_cast<std::streamsize>(head.bytes().size()));
    out.write(body.bytes().data(), static_cast<std::streamsize>(body.bytes().size()));
    if (!out) throw Error("OBB tree cache: cannot write '" + temp + "'");
  }
  std::filesystem::rename(temp, target, ec);
  if (ec) throw Error("OBB tree cache: cannot rename '" + temp + "' to '" + path + "': " +
                      ec.message());
}

// Checks a file written by WriteFramedFile with this magic and key, mapped in `file`, and
// points *body (of *body_size bytes) at its verified body. False with *reason for a bad file.
bool ReadFramedFile(const std::string& path, const MappedFile& file, const char (&magic)[8],
                    const char* what, std::uint64_t key, const char** body,
                    std::uint64_t* body_size, std::string* reason) {
  if (!file.opened()) {
    *reason = std::filesystem::exists(path) ? "unreadable file" : "no file";
    return false;
  }
  Reader head(file.data(), file.size());
  char file_magic[8];
  std::uint32_t version = 0;
  std::uint64_t file_key = 0, size = 0, checksum = 0;
  for (char& c : file_magic)
    if (!head.Get(&c)) {
      *reason = "truncated header";
      return false;
    }
  if (std::memcmp(file_magic, magic, sizeof(file_magic)) != 0) {
    *reason = std::string("not an ") + what + " file (bad magic)";
    return false;
  }
  if (!head.Get(&version) || !head.Get(&file_key) || !head.Get(&size) || !head.Get(&checksum)) {
    *reason = "truncated header";
    return false;
  }
  if (version != kFormatVersion) {
    *reason = "format version " + std::to_string(version) + ", expected " +
              std::to_string(kFormatVersion);
    return false;
  }
  if (file_key != key) {
    *reason = "stale: built from another mesh or other parameters";
    return false;
  }
  if (head.remaining() != size) {
    *reason = "size mismatch (truncated or padded file)";
    return false;
  }
  *body = file.data() + (file.size() - size);
  *body_size = size;
  if (CalcChecksum(*body, size) != checksum) {
    *reason = "checksum mismatch (corrupt file)";
    return false;
  }
  return true;
}

std::string CacheFilePath(const std::string& cache_dir, std::uint64_t key, const char* ext) {
  char name[40];
  std::snprintf(name, sizeof(name), "%016llx.%s", static_cast<unsigned long long>(key), ext);
  return (std::filesystem::path(cache_dir) / name).string();
}

}  // namespace

std::string DefaultObbTreeCacheDir() {
  const char* dir = std::getenv("CLAMPSIM_CACHE_DIR");
  if (dir != nullptr && dir[0] != '\0') return dir;
  return ".cache/clampsim/obbtrees";
}

std::uint64_t CalcObbTreeKey(const geometry::TriangleMesh& mesh, const ObbTreeParams& params) {
  Fnv1a h;
  h.Add(kMagic, sizeof(kMagic));
  h.Add(kFormatVersion);
  h.Add(static_cast<std::uint64_t>(mesh.vertices.size()));
  for (const Eigen::Vector3d& v : mesh.vertices)
    for (int i = 0; i < 3; ++i) h.Add(v[i]);
  h.Add(static_cast<std::uint64_t>(mesh.triangles.size()));
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) h.Add(static_cast<std::int32_t>(t[i]));
  Writer w;
  PutParams(&w, params);
  h.Add(w.bytes().data(), w.bytes().size());
  return h.h;
}

std::uint64_t CalcObbForestKey(const geometry::TriangleMesh& mesh, const ObbTreeParams& params,
                               int max_samples) {
  Fnv1a h;
  h.Add(kForestMagic, sizeof(kForestMagic));
  h.Add(CalcObbTreeKey(mesh, params));
  h.Add(static_cast<std::int64_t>(max_samples));
  return h.h;
}

void WriteObbTreeFile(const ObbTree& tree, std::uint64_t key, const std::string& path) {
  Writer body;
  PutTree(&body, tree);
  WriteFramedFile(kMagic, key, body, path);
}

bool ReadObbTreeFile(const std::string& path, std::uint64_t key, ObbTree* tree,
                     std::string* reason) {
  const MappedFile file(path);
  const char* body = nullptr;
  std::uint64_t size = 0;
  if (!ReadFramedFile(path, file, kMagic, "OBB tree", key, &body, &size, reason)) return false;
  Reader r(body, size);
  ObbTree t;
  if (!GetTree(&r, path, &t, reason)) return false;
  if (!r.done()) {
    *reason = "trailing bytes";
    return false;
  }
  *tree = std::move(t);
  return true;
}

void WriteObbForestFile(const std::vector<ObbTree>& trees, std::uint64_t key,
                        const std::string& path) {
  Writer body;
  body.Put(static_cast<std::uint32_t>(trees.size()));
  for (const ObbTree& tree : trees) PutTree(&body, tree);
  WriteFramedFile(kForestMagic, key, body, path);
}

bool ReadObbForestFile(const std::string& path, std::uint64_t key, std::vector<ObbTree>* trees,
                       std::string* reason) {
  const MappedFile file(path);
  const char* body = nullptr;
  std::uint64_t size = 0;
  if (!ReadFramedFile(path, file, kForestMagic, "OBB forest", key, &body, &size, reason))
    return false;
  Reader r(body, size);
  std::uint32_t count = 0;
  // A tree takes far more than 64 bytes, which bounds a corrupt count.
  if (!r.Get(&count) || count < 1 || count > r.remaining() / 64) {
    *reason = "corrupt tree count";
    return false;
  }
  std::vector<ObbTree> out(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    if (!GetTree(&r, path + " tree " + std::to_string(k + 1), &out[k], reason)) return false;
    if (out[k].params.depth != out[0].params.depth) {
      *reason = "trees of different depth";
      return false;
    }
  }
  if (!r.done()) {
    *reason = "trailing bytes";
    return false;
  }
  *trees = std::move(out);
  return true;
}

namespace {

// The cache protocol shared by trees and forests: read the file named by the key; on any
// rejection build, write and say why.
template <typename Value, typename Read, typename Build, typename Write>
Value LoadOrBuild(std::uint64_t key, const char* ext, const std::string& cache_dir, Read read,
                  Build build, Write write, ObbTreeCacheInfo* info) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  ObbTreeCacheInfo local;
  ObbTreeCacheInfo& out = info != nullptr ? *info : local;
  out = ObbTreeCacheInfo{};
  if (cache_dir.empty()) {
    Value value = build();
    out.status = "uncached";
    out.build_s = elapsed();
    return value;
  }
  out.path = CacheFilePath(cache_dir, key, ext);
  Value value;
  std::string reason;
  if (read(out.path, key, &value, &reason)) {
    out.status = "loaded";
    out.build_s = elapsed();
    return value;
  }
  out.status = reason == "no file" ? "built" : "rebuilt";
  if (out.status == "rebuilt") out.reason = reason;
  value = build();
  write(value, key, out.path);
  out.build_s = elapsed();
  return value;
}

}  // namespace

ObbTree LoadOrBuildObbTree(const geometry::TriangleMesh& mesh, const ObbTreeParams& params,
                           const std::string& context, const std::string& cache_dir,
                           ObbTreeCacheInfo* info) {
  CheckObbTreeParams(params);
  return LoadOrBuild<ObbTree>(
      cache_dir.empty() ? 0 : CalcObbTreeKey(mesh, params), "obbtree", cache_dir,
      ReadObbTreeFile, [&] { return BuildObbTree(mesh, params, context); }, WriteObbTreeFile,
      info);
}

std::vector<ObbTree> LoadOrBuildObbForest(const geometry::TriangleMesh& mesh,
                                          const ObbTreeParams& params, int max_samples,
                                          const std::string& context,
                                          const std::string& cache_dir, ObbTreeCacheInfo* info) {
  CheckObbTreeParams(params);
  if (max_samples < 1)
    throw Error(context + ": max_samples must be >= 1, got " + std::to_string(max_samples));
  return LoadOrBuild<std::vector<ObbTree>>(
      cache_dir.empty() ? 0 : CalcObbForestKey(mesh, params, max_samples), "obbforest",
      cache_dir, ReadObbForestFile,
      [&] { return BuildObbForest(mesh, params, max_samples, context); }, WriteObbForestFile,
      info);
}

}  // namespace clampsim::clamp
