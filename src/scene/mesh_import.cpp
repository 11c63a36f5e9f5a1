// Assimp in a child process (see mesh_import.h): the child imports and writes what it found to a
// pipe; the parent reads it with a deadline and decodes it with every size checked.
#include "mesh_import.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <functional>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "ompl_ddp/scene/scene.h"
#include "ompl_ddp/util/format.h"

namespace ompl_ddp::scene::detail {

namespace {

// No aiProcess_PreTransformVertices: it merges the meshes that share a material, and the
// file's parts must stay apart (see obstacle_files.cpp). The node transforms are applied here.
// Validation first: assimp's later steps abort on some malformed meshes instead of failing.
constexpr unsigned kAssimpSteps = aiProcess_ValidateDataStructure | aiProcess_Triangulate | aiProcess_SortByPType;

// A file descriptor closed when it goes out of scope.
class Fd {
public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

private:
  int fd_;
};

void append(std::string& out, const void* data, std::size_t size) {
  if (size > 0) out.append(static_cast<const char*>(data), size);  // an empty vector's data() may be null
}

// The reply: 'E' and assimp's message, or 'M', the number of meshes and, per mesh, its vertex
// count, its vertices, its triangle count and its triangles (native byte order: the reader is
// this program).
std::string encode(const aiScene& scene) {
  std::string out = "M";
  struct Placed {
    const aiMesh* mesh;
    aiMatrix4x4 transform;
  };
  std::vector<Placed> placed;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack;
  if (scene.mRootNode != nullptr) stack.emplace_back(scene.mRootNode, scene.mRootNode->mTransformation);
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] < scene.mNumMeshes) placed.push_back({scene.mMeshes[node->mMeshes[k]], transform});
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      stack.emplace_back(node->mChildren[c], transform * node->mChildren[c]->mTransformation);
    }
  }
  const auto count = static_cast<std::uint32_t>(placed.size());
  append(out, &count, sizeof count);
  for (const Placed& p : placed) {
    const std::uint32_t nv = p.mesh->mNumVertices;
    append(out, &nv, sizeof nv);
    for (unsigned v = 0; v < nv; ++v) {
      const aiVector3D a = p.transform * p.mesh->mVertices[v];
      const float xyz[3] = {a.x, a.y, a.z};
      append(out, xyz, sizeof xyz);
    }
    std::vector<std::uint32_t> triangles;
    for (unsigned f = 0; f < p.mesh->mNumFaces; ++f) {
      const aiFace& face = p.mesh->mFaces[f];
      if (face.mNumIndices == 3) triangles.insert(triangles.end(), face.mIndices, face.mIndices + 3);
    }
    const auto nt = static_cast<std::uint32_t>(triangles.size() / 3);
    append(out, &nt, sizeof nt);
    append(out, triangles.data(), triangles.size() * sizeof(std::uint32_t));
  }
  return out;
}

// The parent's side of the reply; anything short or inconsistent is refused.
std::vector<ImportedMesh> decode(const std::string& reply, const std::string& origin) {
  const auto cut = [&]() { return SceneError(origin + ": the mesh importer's reply is cut short"); };
  std::size_t at = 1;
  const auto take = [&](void* to, std::size_t size) {
    if (reply.size() - at < size) throw cut();
    if (size == 0) return;  // an empty vector's data() may be null
    std::memcpy(to, reply.data() + at, size);
    at += size;
  };
  std::uint32_t count = 0;
  take(&count, sizeof count);
  std::vector<ImportedMesh> meshes;
  for (std::uint32_t m = 0; m < count; ++m) {
    ImportedMesh mesh;
    std::uint32_t nv = 0, nt = 0;
    take(&nv, sizeof nv);
    if ((reply.size() - at) / (3 * sizeof(float)) < nv) throw cut();
    mesh.xyz.resize(3 * static_cast<std::size_t>(nv));
    take(mesh.xyz.data(), mesh.xyz.size() * sizeof(float));
    take(&nt, sizeof nt);
    if ((reply.size() - at) / (3 * sizeof(std::uint32_t)) < nt) throw cut();
    mesh.triangles.resize(3 * static_cast<std::size_t>(nt));
    take(mesh.triangles.data(), mesh.triangles.size() * sizeof(std::uint32_t));
    meshes.push_back(std::move(mesh));
  }
  if (at != reply.size()) throw cut();
  return meshes;
}

void writeAll(int fd, const std::string& data) {
  for (std::size_t done = 0; done < data.size();) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The first line the child printed (assimp's assertion, a sanitizer's report), for the message.
std::string firstLine(int fd) {
  char text[512];
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  if (n <= 0) return "";
  std::string said(text, static_cast<std::size_t>(n));
  const auto begin = said.find_first_not_of("\n\r ");
  if (begin == std::string::npos) return "";
  said = said.substr(begin, said.find_first_of("\n\r", begin) - begin);
  return said.size() > 200 ? said.substr(0, 200) + "..." : said;
}

std::vector<ImportedMesh> importIsolated(const std::function<const aiScene*(Assimp::Importer&)>& read,
                                         const std::string& origin, double timeout_s) {
  const auto fail = [&](const std::string& why) { return SceneError(origin + ": " + why); };
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) throw fail(std::string("cannot start the mesh importer: ") + std::strerror(errno));
  Fd from_child(ends[0]), to_parent(ends[1]);
  Fd said(::memfd_create("ddp-mesh-import", MFD_CLOEXEC));
  const pid_t child = ::fork();
  if (child < 0) throw fail(std::string("cannot start the mesh importer: ") + std::strerror(errno));
  if (child == 0) {
    // Only this thread lives on in the child; it imports, replies and leaves without running
    // the parent's exit handlers (or its buffered output) a second time.
    if (said.get() >= 0) ::dup2(said.get(), STDERR_FILENO);
    // A crash of assimp ends the child by its signal, not in a handler the parent installed
    // (a fuzzer's or a crash reporter's would treat it as the parent's own crash).
    for (const int s : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(s, SIG_DFL);
    std::string reply;
    try {
      Assimp::Importer importer;
      const aiScene* scene = read(importer);
      reply = scene != nullptr ? encode(*scene) : "E" + std::string(importer.GetErrorString());
    } catch (const std::exception& e) {
      reply = "E" + std::string(e.what());
    } catch (...) {
      reply = "Eassimp threw";
    }
    writeAll(to_parent.get(), reply);
    ::_exit(0);
  }
  to_parent.reset();  // so that the read below ends when the child does
  std::string reply;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (char chunk[1 << 16];;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      throw fail("assimp did not finish reading it within " + util::format("%g", timeout_s) + " s");
    }
    pollfd ready{from_child.get(), POLLIN, 0};
    const int polled = ::poll(&ready, 1, static_cast<int>(std::min(left * 1000.0, 1e6)) + 1);
    if (polled <= 0) continue;  // timed out (checked above) or interrupted
    const ssize_t n = ::read(from_child.get(), chunk, sizeof chunk);
    if (n > 0) {
      reply.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  // A signal, or an exit status where a crash handler (a sanitizer's, a fuzzer's) caught it.
  const bool signalled = WIFSIGNALED(status), failed = WIFEXITED(status) && WEXITSTATUS(status) != 0;
  if (signalled || failed) {
    const std::string how = signalled ? "signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status))
                                      : "exit status " + std::to_string(WEXITSTATUS(status));
    const std::string line = said.get() >= 0 ? firstLine(said.get()) : "";
    throw fail("assimp stopped on it (" + how + ")" + (line.empty() ? "" : ": " + line));
  }
  if (reply.empty()) throw fail("the mesh importer ended without a reply");
  if (reply[0] == 'E') throw fail(reply.substr(1));
  if (reply[0] != 'M') throw fail("the mesh importer's reply is not a mesh");
  return decode(reply, origin);
}

}  // namespace

std::vector<ImportedMesh> importMeshFile(const std::string& path, double timeout_s) {
  // From the file (not memory): formats such as OBJ and DAE may name further files beside it.
  return importIsolated([&](Assimp::Importer& importer) { return importer.ReadFile(path, kAssimpSteps); }, path,
                        timeout_s);
}

std::vector<ImportedMesh> importMeshBytes(const std::string& bytes, const std::string& hint,
                                          const std::string& origin, double timeout_s) {
  return importIsolated(
      [&](Assimp::Importer& importer) {
        return importer.ReadFileFromMemory(bytes.data(), bytes.size(), kAssimpSteps, hint.c_str());
      },
      origin, timeout_s);
}

}  // namespace ompl_ddp::scene::detail
