#include "hobos/tsdf/marching_cubes.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <compare>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace hobos::tsdf {
namespace {

// ---------------------------------------------------------------------------------------------
// Cube geometry. Corner c sits at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1) from the cube's
// minimum corner. Edge e runs along axis a = e / 4; with u = (a + 1) % 3 and v = (a + 2) % 3 its
// lower end has offset (e & 1) along u and ((e >> 1) & 1) along v (and 0 along a).

constexpr int kCubeEdges = 12;
// A case with E crossing edges forming L loops has E - 2L <= 12 - 2 triangles.
constexpr int kMaxCaseTriangles = 10;

constexpr int edgeAxis(int edge) { return edge / 4; }

constexpr int edgeLowerCorner(int edge) {
  const int axis = edge / 4;
  return ((edge & 1) << ((axis + 1) % 3)) | (((edge >> 1) & 1) << ((axis + 2) % 3));
}

constexpr int edgeUpperCorner(int edge) { return edgeLowerCorner(edge) | (1 << edgeAxis(edge)); }

// The edge joining two corners that differ in exactly one axis.
constexpr int edgeBetween(int corner_a, int corner_b) {
  const int diff = corner_a ^ corner_b;
  const int axis = diff == 1 ? 0 : (diff == 2 ? 1 : 2);
  const int lower = corner_a & corner_b;
  const int u_bit = (lower >> ((axis + 1) % 3)) & 1;
  const int v_bit = (lower >> ((axis + 2) % 3)) & 1;
  return axis * 4 + u_bit + 2 * v_bit;
}

// The two cube faces (axis * 2 + side) that contain an edge, as a 6-bit mask.
constexpr int edgeFaceMask(int edge) {
  const int lower = edgeLowerCorner(edge);
  const int u = (edgeAxis(edge) + 1) % 3;
  const int v = (edgeAxis(edge) + 2) % 3;
  return (1 << (u * 2 + ((lower >> u) & 1))) | (1 << (v * 2 + ((lower >> v) & 1)));
}

struct CornerPos {
  float p[3];
};

CornerPos cornerPosition(int corner) {
  return {{float(corner & 1), float((corner >> 1) & 1), float((corner >> 2) & 1)}};
}

CornerPos edgeMidpoint(int edge) {
  const CornerPos a = cornerPosition(edgeLowerCorner(edge));
  const CornerPos b = cornerPosition(edgeUpperCorner(edge));
  return {{0.5f * (a.p[0] + b.p[0]), 0.5f * (a.p[1] + b.p[1]), 0.5f * (a.p[2] + b.p[2])}};
}

// The triangulation of one sign configuration ("case"): bit c of the case index is set when
// corner c is negative (behind the surface).
struct CubeCase {
  std::uint16_t edge_mask = 0;  // edges whose two corners differ in sign
  std::uint8_t num_triangles = 0;
  std::array<std::array<std::uint8_t, 3>, kMaxCaseTriangles> triangles{};
};

// Builds the 256 cases instead of transcribing the classic tables:
//  1. On each of the six faces the crossing edges (0, 2 or 4 of them) are joined into
//     segments. With 4 crossings (diagonal corners of equal sign) each positive corner is cut
//     off by its own segment; this depends only on the face's corner signs, which the cube on
//     the other side of the face sees too, so both cubes put the same segments on it.
//  2. Each segment is directed so that it runs along the boundary of the surface patch as
//     induced by the patch normal N pointing to positive distance: direction = N x n_face,
//     n_face the outward face normal. Every crossing edge lies on exactly two faces, so it has
//     one incoming and one outgoing segment and the segments form closed loops.
//  3. Each loop is fan-triangulated. The fan keeps the loop's direction, so triangles are
//     counter-clockwise seen from the positive side; the fan root is chosen so that no triangle
//     has all three vertices on one cube face (such a triangle would lie flat in the face).
CubeCase buildCubeCase(int case_index) {
  CubeCase out;
  auto negative = [case_index](int corner) { return ((case_index >> corner) & 1) != 0; };
  std::array<int, kCubeEdges> next;
  next.fill(-1);

  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3;
    const int v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      // Corners of the face in cyclic order, and the edge from ring[i] to ring[i + 1].
      std::array<int, 4> ring;
      ring[0] = side << axis;
      ring[1] = ring[0] | (1 << u);
      ring[2] = ring[1] | (1 << v);
      ring[3] = ring[0] | (1 << v);
      std::array<int, 4> ring_edge;
      for (int i = 0; i < 4; ++i) ring_edge[i] = edgeBetween(ring[i], ring[(i + 1) % 4]);

      struct Segment {
        int a, b, reference_corner;
      };
      std::array<Segment, 2> segments;
      int num_segments = 0;
      std::array<int, 4> crossings;
      int num_crossings = 0;
      for (int i = 0; i < 4; ++i)
        if (negative(ring[i]) != negative(ring[(i + 1) % 4])) crossings[num_crossings++] = i;
      if (num_crossings == 2) {
        segments[num_segments++] = {ring_edge[crossings[0]], ring_edge[crossings[1]], ring[0]};
      } else if (num_crossings == 4) {
        for (int i = 0; i < 4; ++i)
          if (!negative(ring[i]))
            segments[num_segments++] = {ring_edge[(i + 3) % 4], ring_edge[i], ring[i]};
      }
      assert(num_crossings == 0 || num_crossings == 2 || num_crossings == 4);

      for (int s = 0; s < num_segments; ++s) {
        Segment seg = segments[s];
        const CornerPos pa = edgeMidpoint(seg.a);
        const CornerPos pb = edgeMidpoint(seg.b);
        const CornerPos pr = cornerPosition(seg.reference_corner);
        // N: in the face plane, from the segment towards the positive side.
        float normal[3];
        const float sign = negative(seg.reference_corner) ? -1.0f : 1.0f;
        for (int k = 0; k < 3; ++k) normal[k] = sign * (pr.p[k] - 0.5f * (pa.p[k] + pb.p[k]));
        float n_face[3] = {0.0f, 0.0f, 0.0f};
        n_face[axis] = side ? 1.0f : -1.0f;
        const float direction[3] = {normal[1] * n_face[2] - normal[2] * n_face[1],
                                    normal[2] * n_face[0] - normal[0] * n_face[2],
                                    normal[0] * n_face[1] - normal[1] * n_face[0]};
        float along = 0.0f;
        for (int k = 0; k < 3; ++k) along += (pb.p[k] - pa.p[k]) * direction[k];
        assert(along != 0.0f);
        if (along < 0.0f) std::swap(seg.a, seg.b);
        assert(next[seg.a] == -1);
        next[seg.a] = seg.b;
      }
    }
  }

  for (int e = 0; e < kCubeEdges; ++e)
    if (negative(edgeLowerCorner(e)) != negative(edgeUpperCorner(e))) out.edge_mask |= 1 << e;

  std::uint16_t visited = 0;
  for (int start = 0; start < kCubeEdges; ++start) {
    if (!((out.edge_mask >> start) & 1) || ((visited >> start) & 1)) continue;
    std::array<int, kCubeEdges> loop;
    int length = 0;
    for (int e = start; !((visited >> e) & 1); e = next[e]) {
      assert(next[e] >= 0);
      visited |= 1 << e;
      loop[length++] = e;
    }
    assert(length >= 3);
    // Fan root: the first whose fan has no triangle lying in a cube face.
    int root = 0;
    for (int r = 0; r < length; ++r) {
      bool flat = false;
      for (int i = 1; i + 1 < length && !flat; ++i) {
        const int common = edgeFaceMask(loop[r]) & edgeFaceMask(loop[(r + i) % length]) &
                           edgeFaceMask(loop[(r + i + 1) % length]);
        flat = common != 0;
      }
      if (!flat) {
        root = r;
        break;
      }
    }
    for (int i = 1; i + 1 < length; ++i) {
      assert(out.num_triangles < kMaxCaseTriangles);
      out.triangles[out.num_triangles++] = {
          static_cast<std::uint8_t>(loop[root]),
          static_cast<std::uint8_t>(loop[(root + i) % length]),
          static_cast<std::uint8_t>(loop[(root + i + 1) % length])};
    }
  }
  assert(visited == out.edge_mask);
  return out;
}

const std::array<CubeCase, 256>& cubeCases() {
  static const std::array<CubeCase, 256> cases = [] {
    std::array<CubeCase, 256> table;
    for (int i = 0; i < 256; ++i) table[i] = buildCubeCase(i);
    return table;
  }();
  return cases;
}

// ---------------------------------------------------------------------------------------------
// Meshing.
//
// Blocks are meshed in a lexicographic order whose slowest axis ("major") is the layer's
// longest. The sorted blocks are cut into chunks of whole slabs (blocks with the same major
// coordinate); chunks are meshed independently (in parallel), then merged: a vertex that two
// consecutive chunks both created (on the slab face between them) keeps the first chunk's copy.
// The merged mesh is exactly the one a single pass over all blocks would give (same vertex
// order), so the result does not depend on the number of threads.

constexpr int kCacheSide = kBlockVoxels + 1;  // a block and one voxel layer of its + neighbours
constexpr int kCacheVoxels = kCacheSide * kCacheSide * kCacheSide;
constexpr int kEdgesPerBlock = kVoxelsPerBlock * 3;  // each voxel owns the 3 edges to its + side
constexpr std::uint32_t kNoVertex = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kBlocksPerChunk = 64;  // least blocks in a parallel chunk

static_assert(kBlockVoxels == 8, "the row bit masks below assume 8-voxel blocks");

constexpr int cacheIndex(int x, int y, int z) { return x + kCacheSide * (y + kCacheSide * z); }

// Lexicographic block order: by axes[0] (the major axis), then axes[1], then axes[2]. Any such
// order puts B + {0,1}^3 at or after B.
struct BlockOrder {
  std::array<int, 3> axes = {2, 1, 0};

  bool operator()(const BlockIndex& a, const BlockIndex& b) const {
    for (const int axis : axes)
      if (a[axis] != b[axis]) return a[axis] < b[axis];
    return false;
  }
};

// A vertex's identity: the global voxel index of its edge's lower end, and the edge's axis.
struct VertexKey {
  std::int32_t x, y, z, axis;
  auto operator<=>(const VertexKey&) const = default;
};
using KeyedVertex = std::pair<VertexKey, std::uint32_t>;  // key, vertex id in its chunk

struct ChunkMesh {
  std::vector<Vec3f> vertices;
  std::vector<Vec3f> normal_sums;         // area-weighted face normals, not yet normalised
  std::vector<std::uint8_t> vertex_edge;  // per vertex: axis * 2 + (positive end is upper)
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<KeyedVertex> head;  // on the chunk's first slab face: maybe also in the previous
  std::vector<KeyedVertex> tail;  // owned by a block past the chunk: maybe also in the next
};

class ChunkMesher {
 public:
  ChunkMesher(const TsdfLayer& layer, const MeshingConfig& config, const BlockOrder& order,
              int first_slab, int last_slab)
      : layer_(layer),
        config_(config),
        order_(order),
        major_(order.axes[0]),
        first_slab_(first_slab),
        last_slab_(last_slab),
        voxel_size_(layer.voxelSize()),
        cases_(cubeCases()),
        slot_of_block_(order) {}

  // Blocks must come in increasing order_.
  void meshBlock(const BlockIndex& index, const Block& block);
  ChunkMesh finish();

 private:
  void fillCache(const BlockIndex& index, const Block& block);
  std::uint32_t vertexId(const BlockIndex& index, int x, int y, int z, int edge);

  const TsdfLayer& layer_;
  const MeshingConfig& config_;
  const BlockOrder order_;
  const int major_;
  const int first_slab_, last_slab_;  // major block coordinates covered by the chunk
  const float voxel_size_;
  const std::array<CubeCase, 256>& cases_;

  // The block being meshed and its + neighbours: distances, and per (y, z) row bit masks of
  // the observed and of the negative voxels (bit x).
  std::array<float, kCacheVoxels> distance_{};
  std::array<std::uint16_t, kCacheSide * kCacheSide> observed_rows_{};
  std::array<std::uint16_t, kCacheSide * kCacheSide> negative_rows_{};

  // Vertex sharing: each block that owns a vertex gets a dense slot of kEdgesPerBlock ids in
  // vertex_ids_ (the edge of voxel v along axis a is owned by the block of v). The cubes of
  // block B only reach owners B + {0,1}^3, which are not before B, so when B is meshed the
  // slots of owners before B are no longer needed and are recycled: only a thin front of slots
  // is alive, and it stays in cache.
  std::map<BlockIndex, std::uint32_t, BlockOrder> slot_of_block_;
  std::vector<std::uint32_t> free_slots_;
  std::vector<std::uint32_t> vertex_ids_;
  std::array<std::int64_t, 8> owner_slot_{};  // per + neighbour of the current block, -1: unknown

  ChunkMesh out_;
};

void ChunkMesher::fillCache(const BlockIndex& index, const Block& block) {
  std::array<const Block*, 8> sources;  // this block and its + neighbours, by offset bits
  sources[0] = &block;
  for (int n = 1; n < 8; ++n)
    sources[n] = layer_.findBlock(index + BlockIndex(n & 1, (n >> 1) & 1, (n >> 2) & 1));
  const float min_weight = config_.min_weight;
  for (int z = 0; z < kCacheSide; ++z) {
    for (int y = 0; y < kCacheSide; ++y) {
      const int row = y + kCacheSide * z;
      const int yz_bits = ((y >> 3) << 1) | ((z >> 3) << 2);
      std::uint16_t observed = 0;
      std::uint16_t negative = 0;
      float* distances = &distance_[cacheIndex(0, y, z)];
      if (const Block* source = sources[yz_bits]) {
        const Voxel* voxels = &source->at(0, y & 7, z & 7);
        for (int x = 0; x < kBlockVoxels; ++x) {
          distances[x] = voxels[x].distance_m;
          observed |= static_cast<std::uint16_t>(voxels[x].weight >= min_weight) << x;
          negative |= static_cast<std::uint16_t>(voxels[x].distance_m < 0.0f) << x;
        }
      }
      if (const Block* source = sources[yz_bits | 1]) {
        const Voxel& voxel = source->at(0, y & 7, z & 7);
        distances[kBlockVoxels] = voxel.distance_m;
        observed |= static_cast<std::uint16_t>(voxel.weight >= min_weight) << kBlockVoxels;
        negative |= static_cast<std::uint16_t>(voxel.distance_m < 0.0f) << kBlockVoxels;
      }
      observed_rows_[row] = observed;
      negative_rows_[row] = negative;
    }
  }
}

std::uint32_t ChunkMesher::vertexId(const BlockIndex& index, int x, int y, int z, int edge) {
  // Lower end of the edge in cache coordinates (0..8), and the block that owns it.
  const int lower = edgeLowerCorner(edge);
  const int axis = edgeAxis(edge);
  const VoxelIndex local(x + (lower & 1), y + ((lower >> 1) & 1), z + ((lower >> 2) & 1));
  const int owner = (local.x() >> 3) | ((local.y() >> 3) << 1) | ((local.z() >> 3) << 2);
  const BlockIndex owner_offset(owner & 1, (owner >> 1) & 1, owner >> 2);
  std::int64_t& slot = owner_slot_[owner];
  if (slot < 0) {
    const BlockIndex owner_index = index + owner_offset;
    auto it = slot_of_block_.find(owner_index);
    if (it == slot_of_block_.end()) {
      std::uint32_t new_slot;
      if (free_slots_.empty()) {
        new_slot = static_cast<std::uint32_t>(vertex_ids_.size());
        vertex_ids_.resize(vertex_ids_.size() + kEdgesPerBlock, kNoVertex);
      } else {
        new_slot = free_slots_.back();
        free_slots_.pop_back();
        std::fill_n(vertex_ids_.begin() + new_slot, kEdgesPerBlock, kNoVertex);
      }
      it = slot_of_block_.emplace(owner_index, new_slot).first;
    }
    slot = it->second;
  }
  std::uint32_t& id =
      vertex_ids_[slot + linearVoxelIndex(local.x() & 7, local.y() & 7, local.z() & 7) * 3 + axis];
  if (id != kNoVertex) return id;

  // The zero crossing of d(t) = d0 + t (d1 - d0) on the edge.
  const int step = axis == 0 ? 1 : (axis == 1 ? kCacheSide : kCacheSide * kCacheSide);
  const int at = cacheIndex(local.x(), local.y(), local.z());
  const float d0 = distance_[at];
  const float d1 = distance_[at + step];
  const float t = d0 / (d0 - d1);
  const VoxelIndex global = index * kBlockVoxels + local;
  Vec3f position((float(global.x()) + 0.5f) * voxel_size_, (float(global.y()) + 0.5f) * voxel_size_,
                 (float(global.z()) + 0.5f) * voxel_size_);
  position[axis] = (float(global[axis]) + 0.5f + t) * voxel_size_;

  id = static_cast<std::uint32_t>(out_.vertices.size());
  out_.vertices.push_back(position);
  out_.vertex_edge.push_back(static_cast<std::uint8_t>(axis * 2 + (d0 < 0.0f ? 1 : 0)));
  const int owner_slab = index[major_] + owner_offset[major_];
  const bool on_head = owner_slab == first_slab_ && local[major_] == 0;
  if (on_head || owner_slab > last_slab_) {
    const KeyedVertex keyed{{global.x(), global.y(), global.z(), axis}, id};
    (on_head ? out_.head : out_.tail).push_back(keyed);
  }
  return id;
}

void ChunkMesher::meshBlock(const BlockIndex& index, const Block& block) {
  while (!slot_of_block_.empty() && order_(slot_of_block_.begin()->first, index)) {
    free_slots_.push_back(slot_of_block_.begin()->second);
    slot_of_block_.erase(slot_of_block_.begin());
  }
  fillCache(index, block);
  owner_slot_.fill(-1);
  for (int z = 0; z < kBlockVoxels; ++z) {
    for (int y = 0; y < kBlockVoxels; ++y) {
      const int r00 = y + kCacheSide * z;  // rows (y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1)
      const int r10 = r00 + 1;
      const int r01 = r00 + kCacheSide;
      const int r11 = r01 + 1;
      const unsigned all_observed =
          observed_rows_[r00] & observed_rows_[r10] & observed_rows_[r01] & observed_rows_[r11];
      const unsigned n00 = negative_rows_[r00], n10 = negative_rows_[r10];
      const unsigned n01 = negative_rows_[r01], n11 = negative_rows_[r11];
      const unsigned any_negative = n00 | n10 | n01 | n11;
      const unsigned all_negative = n00 & n10 & n01 & n11;
      // Bit x: cube x has all 8 corners observed, and corners of both signs.
      const unsigned valid = all_observed & (all_observed >> 1);
      const unsigned mixed =
          (any_negative | (any_negative >> 1)) & ~(all_negative & (all_negative >> 1));
      unsigned cubes = valid & mixed & 0xFFu;
      while (cubes != 0) {
        const int x = std::countr_zero(cubes);
        cubes &= cubes - 1;
        const unsigned case_index = ((n00 >> x) & 3u) | (((n10 >> x) & 3u) << 2) |
                                    (((n01 >> x) & 3u) << 4) | (((n11 >> x) & 3u) << 6);
        const CubeCase& cube_case = cases_[case_index];
        std::array<std::uint32_t, kCubeEdges> ids;
        for (unsigned edges = cube_case.edge_mask; edges != 0; edges &= edges - 1) {
          const int edge = std::countr_zero(edges);
          ids[edge] = vertexId(index, x, y, z, edge);
        }
        for (int t = 0; t < cube_case.num_triangles; ++t) {
          const auto& tri = cube_case.triangles[t];
          out_.triangles.push_back({ids[tri[0]], ids[tri[1]], ids[tri[2]]});
        }
      }
    }
  }
}

ChunkMesh ChunkMesher::finish() {
  if (config_.compute_normals) {
    // Area-weighted face normals: |(b - a) x (c - a)| is twice the triangle's area.
    out_.normal_sums.assign(out_.vertices.size(), Vec3f::Zero());
    for (const auto& tri : out_.triangles) {
      const Vec3f& a = out_.vertices[tri[0]];
      const Vec3f face = (out_.vertices[tri[1]] - a).cross(out_.vertices[tri[2]] - a);
      for (const std::uint32_t v : tri) out_.normal_sums[v] += face;
    }
  }
  return std::move(out_);
}

// Unit normals from the sums; a vertex whose triangles are all degenerate gets the direction of
// its edge towards the positive end.
void normaliseNormals(std::vector<Vec3f>& normals, const std::vector<std::uint8_t>& vertex_edge,
                      std::size_t begin, std::size_t end) {
  for (std::size_t v = begin; v < end; ++v) {
    const float norm = normals[v].norm();
    if (norm > 0.0f && std::isfinite(norm)) {
      normals[v] /= norm;
    } else {
      normals[v] = Vec3f::Zero();
      normals[v][vertex_edge[v] >> 1] = (vertex_edge[v] & 1) ? 1.0f : -1.0f;
    }
  }
}

// Joins the chunk meshes into one: vertices created by two consecutive chunks (the tail of the
// first, the head of the second, same key) keep the first chunk's copy.
TriangleMesh mergeChunks(std::vector<ChunkMesh>& chunks, bool normals) {
  const std::size_t n = chunks.size();
  // remap[c][local vertex] = global vertex; dropped[c]: (local vertex, the previous chunk's
  // local vertex with the same key), sorted.
  std::vector<std::vector<std::uint32_t>> remap(n);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> dropped(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t c) {
    remap[c].assign(chunks[c].vertices.size(), 0);
    if (c == 0) return;
    std::vector<KeyedVertex> tail = chunks[c - 1].tail;
    std::vector<KeyedVertex>& head = chunks[c].head;
    std::sort(tail.begin(), tail.end());
    std::sort(head.begin(), head.end());
    auto t = tail.begin();
    for (const KeyedVertex& h : head) {
      while (t != tail.end() && t->first < h.first) ++t;
      if (t != tail.end() && t->first == h.first) dropped[c].emplace_back(h.second, t->second);
    }
    std::sort(dropped[c].begin(), dropped[c].end());
  });

  std::vector<std::size_t> vertex_offset(n + 1, 0), triangle_offset(n + 1, 0);
  for (std::size_t c = 0; c < n; ++c) {
    vertex_offset[c + 1] = vertex_offset[c] + chunks[c].vertices.size() - dropped[c].size();
    triangle_offset[c + 1] = triangle_offset[c] + chunks[c].triangles.size();
  }
  TriangleMesh mesh;
  mesh.vertices.resize(vertex_offset[n]);
  if (normals) mesh.normals.resize(vertex_offset[n]);
  std::vector<std::uint8_t> vertex_edge(vertex_offset[n]);
  mesh.triangles.resize(triangle_offset[n]);

  // Kept vertices, in order.
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t c) {
    const ChunkMesh& chunk = chunks[c];
    std::size_t next = vertex_offset[c];
    auto drop = dropped[c].begin();
    for (std::uint32_t v = 0; v < chunk.vertices.size(); ++v) {
      if (drop != dropped[c].end() && drop->first == v) {
        ++drop;
        continue;
      }
      remap[c][v] = static_cast<std::uint32_t>(next);
      mesh.vertices[next] = chunk.vertices[v];
      vertex_edge[next] = chunk.vertex_edge[v];
      if (normals) mesh.normals[next] = chunk.normal_sums[v];
      ++next;
    }
  });
  // Dropped vertices: the previous chunk's copy (never itself dropped, as a chunk's tail and
  // head are disjoint) also collects this chunk's face normals.
  for (std::size_t c = 1; c < n; ++c)
    for (const auto& [local, previous] : dropped[c]) {
      const std::uint32_t global = remap[c - 1][previous];
      remap[c][local] = global;
      if (normals) mesh.normals[global] += chunks[c].normal_sums[local];
    }

  tbb::parallel_for(std::size_t(0), n, [&](std::size_t c) {
    const std::vector<std::uint32_t>& map = remap[c];
    std::size_t out = triangle_offset[c];
    for (const auto& tri : chunks[c].triangles)
      mesh.triangles[out++] = {map[tri[0]], map[tri[1]], map[tri[2]]};
    if (normals)
      normaliseNormals(mesh.normals, vertex_edge, vertex_offset[c], vertex_offset[c + 1]);
  });
  return mesh;
}

TriangleMesh meshBlocks(const TsdfLayer& layer, std::vector<BlockIndex> blocks,
                        const MeshingConfig& config) {
  assert(config.isValid());
  // Only blocks present in the layer, once each.
  blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                              [&](const BlockIndex& b) { return layer.findBlock(b) == nullptr; }),
               blocks.end());
  if (blocks.empty()) return {};

  // The major axis is the longest extent of the blocks (ties: z, then y).
  BlockIndex lo = blocks.front(), hi = blocks.front();
  for (const BlockIndex& b : blocks) {
    lo = lo.cwiseMin(b);
    hi = hi.cwiseMax(b);
  }
  const BlockIndex extent = hi - lo;
  BlockOrder order;
  if (extent.x() > extent.y() && extent.x() > extent.z()) {
    order.axes = {0, 2, 1};
  } else if (extent.y() > extent.z()) {
    order.axes = {1, 2, 0};
  }
  const int major = order.axes[0];
  std::sort(blocks.begin(), blocks.end(), order);
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  std::vector<const Block*> block_data(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) block_data[i] = layer.findBlock(blocks[i]);

  // Chunks of whole slabs, about blocks / (2 * threads) blocks each: few chunks, as each costs
  // fresh memory and a merge, but more than one per thread, for balance.
  const int threads =
      config.num_threads == 0 ? tbb::this_task_arena::max_concurrency() : config.num_threads;
  std::vector<std::size_t> chunk_begin = {0};
  if (threads > 1) {
    const std::size_t target =
        std::max(kBlocksPerChunk, blocks.size() / (2 * static_cast<std::size_t>(threads)));
    for (std::size_t i = 1; i < blocks.size(); ++i)
      if (i - chunk_begin.back() >= target && blocks[i][major] != blocks[i - 1][major])
        chunk_begin.push_back(i);
  }
  chunk_begin.push_back(blocks.size());
  const std::size_t num_chunks = chunk_begin.size() - 1;

  std::vector<ChunkMesh> chunks(num_chunks);
  auto mesh_chunk = [&](std::size_t c) {
    const std::size_t begin = chunk_begin[c], end = chunk_begin[c + 1];
    ChunkMesher mesher(layer, config, order, blocks[begin][major], blocks[end - 1][major]);
    for (std::size_t i = begin; i < end; ++i) mesher.meshBlock(blocks[i], *block_data[i]);
    chunks[c] = mesher.finish();
  };

  if (num_chunks == 1) {
    mesh_chunk(0);
    ChunkMesh& chunk = chunks[0];
    TriangleMesh mesh;
    mesh.vertices = std::move(chunk.vertices);
    mesh.triangles = std::move(chunk.triangles);
    if (config.compute_normals) {
      mesh.normals = std::move(chunk.normal_sums);
      normaliseNormals(mesh.normals, chunk.vertex_edge, 0, mesh.normals.size());
    }
    return mesh;
  }
  TriangleMesh mesh;
  auto run = [&] {
    tbb::parallel_for(std::size_t(0), num_chunks, mesh_chunk);
    mesh = mergeChunks(chunks, config.compute_normals);
  };
  if (config.num_threads > 1) {
    tbb::task_arena arena(config.num_threads);
    arena.execute(run);
  } else {
    run();
  }
  return mesh;
}

}  // namespace

bool MeshingConfig::isValid(std::string* error) const {
  std::string reason;
  if (!(min_weight > 0.0f) || !std::isfinite(min_weight))
    reason = "min_weight must be finite and > 0, got " + std::to_string(min_weight);
  else if (num_threads < 0)
    reason = "num_threads must be 0 (all cores) or positive, got " + std::to_string(num_threads);
  if (reason.empty()) return true;
  if (error) *error = "MeshingConfig: " + reason;
  return false;
}

TriangleMesh extractMesh(const TsdfLayer& layer, const MeshingConfig& config) {
  std::vector<BlockIndex> blocks;
  blocks.reserve(layer.numBlocks());
  for (const auto& [index, block] : layer.blocks()) blocks.push_back(index);
  return meshBlocks(layer, std::move(blocks), config);
}

TriangleMesh extractMesh(const TsdfLayer& layer, const std::vector<BlockIndex>& blocks,
                         const MeshingConfig& config) {
  return meshBlocks(layer, blocks, config);
}

}  // namespace hobos::tsdf
