#include "clamp/obb_tree_cache.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

#include "common/error.h"

namespace clampsim::clamp {
namespace {

constexpr char kMagic[8] = {'C', 'S', 'O', 'B', 'B', 'T', 'R', 'E'};
// Bump whenever the file layout or the build algorithm changes, so old files become stale.
constexpr std::uint32_t kFormatVersion = 2;

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void Add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ULL;
    }
  }
  // FNV-1a over 64-bit words (the tail byte-wise): the same mixing, eight times fewer steps, so
  // checking a few megabytes of cache costs about a millisecond.
  void AddWords(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, p + i, 8);
      h ^= word;
      h *= 1099511628211ULL;
    }
    Add(p + i, n - i);
  }
  template <typename T>
  void Add(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    Add(&value, sizeof(T));
  }
};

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

void WriteObbTreeFile(const ObbTree& tree, std::uint64_t key, const std::string& path) {
  Writer body;
  PutParams(&body, tree.params);
  body.Put(static_cast<std::uint64_t>(tree.samples.size()));
  for (std::size_t i = 0; i < tree.samples.size(); ++i) {
    body.PutVector(tree.samples[i].p_MS);
    body.PutVector(tree.samples[i].n_M);
    body.Put(tree.sample_codes[i]);
  }
  body.Put(static_cast<std::uint32_t>(tree.levels.size()));
  for (const std::vector<ObbTreeNode>& level : tree.levels) {
    body.Put(static_cast<std::uint64_t>(level.size()));
    for (const ObbTreeNode& node : level) {
      body.PutVector(node.box.p_WBo);
      for (int i = 0; i < 9; ++i) body.Put(node.box.R_WB(i / 3, i % 3));
      body.PutVector(node.box.half);
      body.PutVector(node.p_MC);
      body.Put(static_cast<std::int32_t>(node.first_sample));
      body.Put(static_cast<std::int32_t>(node.sample_count));
      body.Put(static_cast<std::int32_t>(node.first_child));
      body.Put(static_cast<std::int32_t>(node.child_count));
    }
  }
  Fnv1a checksum;
  checksum.AddWords(body.bytes().data(), body.bytes().size());
  Writer head;
  for (char c : kMagic) head.Put(c);
  head.Put(kFormatVersion);
  head.Put(key);
  head.Put(static_cast<std::uint64_t>(body.bytes().size()));
  head.Put(checksum.h);

  std::error_code ec;
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
  const std::string temp = path + ".tmp";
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

bool ReadObbTreeFile(const std::string& path, std::uint64_t key, ObbTree* tree,
                     std::string* reason) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *reason = "no file";
    return false;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff file_size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::vector<char> bytes(file_size > 0 ? static_cast<std::size_t>(file_size) : 0);
  if (!bytes.empty() && !in.read(bytes.data(), file_size)) {
    *reason = "unreadable file";
    return false;
  }
  Reader head(bytes.data(), bytes.size());
  char magic[8];
  std::uint32_t version = 0;
  std::uint64_t file_key = 0, size = 0, checksum = 0;
  for (char& c : magic)
    if (!head.Get(&c)) {
      *reason = "truncated header";
      return false;
    }
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    *reason = "not an OBB tree file (bad magic)";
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
  const char* body_data = bytes.data() + (bytes.size() - size);
  Fnv1a sum;
  sum.AddWords(body_data, size);
  if (sum.h != checksum) {
    *reason = "checksum mismatch (corrupt file)";
    return false;
  }
  Reader r(body_data, size);
  ObbTree t;
  std::uint64_t n_samples = 0;
  if (!GetParams(&r, &t.params) || !r.Get(&n_samples) ||
      n_samples > r.remaining() / (6 * sizeof(double) + sizeof(std::uint16_t))) {
    *reason = "corrupt sample block";
    return false;
  }
  t.samples.resize(n_samples);
  t.sample_codes.resize(n_samples);
  for (std::uint64_t i = 0; i < n_samples; ++i)
    if (!r.GetVector(&t.samples[i].p_MS) || !r.GetVector(&t.samples[i].n_M) ||
        !r.Get(&t.sample_codes[i])) {
      *reason = "corrupt sample block";
      return false;
    }
  std::uint32_t n_levels = 0;
  if (!r.Get(&n_levels) || n_levels < 1 || n_levels > 32) {
    *reason = "corrupt level count";
    return false;
  }
  t.levels.resize(n_levels);
  for (std::vector<ObbTreeNode>& level : t.levels) {
    std::uint64_t n_nodes = 0;
    constexpr std::size_t kNodeBytes = 18 * sizeof(double) + 4 * sizeof(std::int32_t);
    if (!r.Get(&n_nodes) || n_nodes > r.remaining() / kNodeBytes) {
      *reason = "corrupt node block";
      return false;
    }
    level.resize(n_nodes);
    for (ObbTreeNode& node : level) {
      bool ok = r.GetVector(&node.box.p_WBo);
      for (int i = 0; i < 9 && ok; ++i) ok = r.Get(&node.box.R_WB(i / 3, i % 3));
      std::int32_t first_sample = 0, sample_count = 0, first_child = 0, child_count = 0;
      ok = ok && r.GetVector(&node.box.half) && r.GetVector(&node.p_MC) &&
           r.Get(&first_sample) && r.Get(&sample_count) && r.Get(&first_child) &&
           r.Get(&child_count);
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
  if (!r.done()) {
    *reason = "trailing bytes";
    return false;
  }
  try {
    CheckObbTreeStructure(t, path);
  } catch (const Error& e) {
    *reason = e.what();
    return false;
  }
  ComputeHistograms(&t);
  *tree = std::move(t);
  return true;
}

ObbTree LoadOrBuildObbTree(const geometry::TriangleMesh& mesh, const ObbTreeParams& params,
                           const std::string& context, const std::string& cache_dir,
                           ObbTreeCacheInfo* info) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  ObbTreeCacheInfo local;
  ObbTreeCacheInfo& out = info != nullptr ? *info : local;
  out = ObbTreeCacheInfo{};
  CheckObbTreeParams(params);
  if (cache_dir.empty()) {
    ObbTree tree = BuildObbTree(mesh, params, context);
    out.status = "uncached";
    out.build_s = elapsed();
    return tree;
  }
  const std::uint64_t key = CalcObbTreeKey(mesh, params);
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx.obbtree", static_cast<unsigned long long>(key));
  out.path = (std::filesystem::path(cache_dir) / name).string();
  ObbTree tree;
  std::string reason;
  if (ReadObbTreeFile(out.path, key, &tree, &reason)) {
    out.status = "loaded";
    out.build_s = elapsed();
    return tree;
  }
  out.status = reason == "no file" ? "built" : "rebuilt";
  if (out.status == "rebuilt") out.reason = reason;
  tree = BuildObbTree(mesh, params, context);
  WriteObbTreeFile(tree, key, out.path);
  out.build_s = elapsed();
  return tree;
}

}  // namespace clampsim::clamp
