#include "hobos/explore/grid_codec.h"

#include <zstd.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "hobos/core/bytes.h"
#include "hobos/core/crc32.h"
#include "hobos/explore/grid_merge.h"

namespace hobos::explore {
namespace {

constexpr std::string_view kMagic = "HOBG";
constexpr std::uint16_t kVersion = 1;
constexpr std::uint16_t kKindGrid = 1;
constexpr std::uint16_t kKindDelta = 2;
constexpr std::size_t kFrameHeaderBytes = 4 + 2 + 2 + 8;
constexpr std::size_t kGeometryBytes = 7 * 8 + 3 * 4 + 2 * 8;
// Statuses of the largest grid and as many intention cells, with room for the headers.
constexpr std::uint64_t kMaxPayloadBytes =
    ExplorationGridConfig::kMaxCells * 8 + (std::uint64_t{1} << 20);

struct CCtxDeleter {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};

void putGeometry(ByteWriter& out, const ExplorationGridConfig& geometry, std::uint64_t since,
                 std::uint64_t generation) {
  for (int axis = 0; axis < 3; ++axis) out.put<double>(geometry.box_world.min[axis]);
  for (int axis = 0; axis < 3; ++axis) out.put<double>(geometry.box_world.max[axis]);
  out.put<double>(geometry.cell_size_m);
  const Vec3i dims = geometry.dims();
  for (int axis = 0; axis < 3; ++axis) out.put<std::int32_t>(dims[axis]);
  out.put<std::uint64_t>(since);
  out.put<std::uint64_t>(generation);
}

void putIds(ByteWriter& out, std::span<const CellId> ids) {
  std::int64_t previous = -1;
  for (const CellId id : ids) {
    out.put<std::uint32_t>(std::uint32_t(std::int64_t(id) - previous));
    previous = id;
  }
}

void putIntentions(ByteWriter& out, const std::vector<RobotIntentions>& intentions) {
  out.put<std::uint32_t>(std::uint32_t(intentions.size()));
  for (const RobotIntentions& set : intentions) {
    out.put<std::uint32_t>(set.robot);
    out.put<std::uint64_t>(set.epoch);
    out.put<std::uint32_t>(std::uint32_t(set.cells.size()));
    putIds(out, set.cells);
  }
}

std::vector<std::uint8_t> frame(std::uint16_t kind, const std::vector<std::uint8_t>& raw,
                                int zstd_level) {
  ByteWriter out;
  out.putMagic(kMagic);
  out.put<std::uint16_t>(kVersion);
  out.put<std::uint16_t>(kind);
  out.put<std::uint64_t>(raw.size());
  std::vector<std::uint8_t>& bytes = out.bytes();
  const std::size_t header = bytes.size();
  bytes.resize(header + ZSTD_compressBound(raw.size()));
  const std::unique_ptr<ZSTD_CCtx, CCtxDeleter> cctx(ZSTD_createCCtx());
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_compressionLevel, zstd_level);
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_checksumFlag, 1);
  const std::size_t written = ZSTD_compress2(cctx.get(), bytes.data() + header,
                                             bytes.size() - header, raw.data(), raw.size());
  if (ZSTD_isError(written)) throw std::runtime_error(ZSTD_getErrorName(written));
  bytes.resize(header + written);
  out.put<std::uint32_t>(crc32(bytes));
  return std::move(bytes);
}

// Checks the frame and returns the decompressed payload.
std::vector<std::uint8_t> unframe(std::span<const std::uint8_t> bytes, std::uint16_t kind,
                                  const std::string& source) {
  ByteReader in(bytes, source);
  in.expectMagic(kMagic, "HOBOS exploration grid");
  if (bytes.size() < kFrameHeaderBytes + sizeof(std::uint32_t))
    in.fail("truncated: " + std::to_string(bytes.size()) +
            " bytes cannot hold the header and the checksum");
  const std::span<const std::uint8_t> body = bytes.first(bytes.size() - sizeof(std::uint32_t));
  ByteReader tail(bytes.subspan(body.size()), source);
  if (crc32(body) != tail.get<std::uint32_t>("checksum"))
    in.fail("checksum mismatch, the bytes are damaged or truncated");
  if (const auto version = in.get<std::uint16_t>("version"); version != kVersion)
    in.fail("unsupported exploration grid version " + std::to_string(version));
  const auto got_kind = in.get<std::uint16_t>("kind");
  if (got_kind != kKindGrid && got_kind != kKindDelta) in.fail("unknown kind");
  if (got_kind != kind)
    in.fail(kind == kKindGrid ? "a grid delta, not a whole grid" : "a whole grid, not a delta");
  const auto raw_size = in.get<std::uint64_t>("payload size");
  const std::span<const std::uint8_t> compressed = in.take(in.remaining() - 4, "payload");

  const unsigned long long frame_size =
      ZSTD_getFrameContentSize(compressed.data(), compressed.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR || frame_size == ZSTD_CONTENTSIZE_UNKNOWN)
    in.fail("compressed payload is not a valid zstd frame");
  if (frame_size != raw_size) in.fail("payload size does not match the compressed frame");
  if (raw_size < kGeometryBytes || raw_size > kMaxPayloadBytes)
    in.fail("implausible payload size " + std::to_string(raw_size));
  std::vector<std::uint8_t> raw(raw_size);
  const std::size_t got =
      ZSTD_decompress(raw.data(), raw.size(), compressed.data(), compressed.size());
  if (ZSTD_isError(got))
    in.fail(std::string("corrupt compressed payload: ") + ZSTD_getErrorName(got));
  if (got != raw_size) in.fail("payload shorter than declared");
  return raw;
}

struct Geometry {
  ExplorationGridConfig config;
  std::size_t num_cells = 0;
  std::uint64_t since = 0;
  std::uint64_t generation = 0;
};

Geometry getGeometry(ByteReader& in) {
  Geometry g;
  for (int axis = 0; axis < 3; ++axis) g.config.box_world.min[axis] = in.get<double>("box min");
  for (int axis = 0; axis < 3; ++axis) g.config.box_world.max[axis] = in.get<double>("box max");
  g.config.cell_size_m = in.get<double>("cell size");
  std::string error;
  if (!g.config.isValid(&error)) in.fail(error);
  Vec3i dims;
  for (int axis = 0; axis < 3; ++axis) dims[axis] = in.get<std::int32_t>("cell count");
  if (dims != g.config.dims()) in.fail("cell counts do not match the box and cell size");
  g.num_cells = std::size_t(dims.x()) * dims.y() * dims.z();
  g.since = in.get<std::uint64_t>("since generation");
  g.generation = in.get<std::uint64_t>("generation");
  if (g.generation < g.since) in.fail("generation precedes since-generation");
  return g;
}

std::uint32_t getStatus(ByteReader& in) {
  const auto status = in.get<std::uint32_t>("cell status");
  if (status & ~kSharedMask) in.fail("cell status with bits other than Explored and Occupied");
  if ((status & kOccupiedBit) && !(status & kExploredBit))
    in.fail("cell status occupied but not explored");
  return status;
}

std::vector<CellId> getIds(ByteReader& in, std::size_t count, std::size_t num_cells,
                           const char* what) {
  if (count > num_cells || std::uint64_t(count) * 4 > in.remaining())
    in.fail(std::string("implausible ") + what + " count " + std::to_string(count));
  std::vector<CellId> ids(count);
  std::int64_t id = -1;
  for (CellId& out : ids) {
    const auto gap = in.get<std::uint32_t>(what);
    id += gap;
    if (gap == 0 || id >= std::int64_t(num_cells))
      in.fail(std::string(what) + " out of order or outside the grid");
    out = CellId(id);
  }
  return ids;
}

std::vector<RobotIntentions> getIntentions(ByteReader& in, std::size_t num_cells) {
  const auto count = in.get<std::uint32_t>("intention set count");
  if (std::uint64_t(count) * 16 > in.remaining()) in.fail("implausible intention set count");
  std::vector<RobotIntentions> sets(count);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    RobotIntentions& set = sets[i];
    set.robot = in.get<std::uint32_t>("robot id");
    if (i > 0 && set.robot <= sets[i - 1].robot) in.fail("intention sets out of robot order");
    set.epoch = in.get<std::uint64_t>("intention epoch");
    if (set.epoch == 0) in.fail("intention set with epoch 0");
    set.cells =
        getIds(in, in.get<std::uint32_t>("intention cell count"), num_cells, "intention cell");
  }
  return sets;
}

std::vector<RobotIntentions> intentionsOf(const ExplorationGrid& grid) {
  std::vector<RobotIntentions> sets;
  for (const auto& [robot, set] : grid.intentions()) sets.push_back({robot, set.epoch, set.cells});
  return sets;
}

}  // namespace

std::vector<std::uint8_t> encodeGrid(const ExplorationGrid& grid, int zstd_level) {
  ByteWriter payload;
  payload.bytes().reserve(kGeometryBytes + 4 * grid.numCells() + 4);
  putGeometry(payload, grid.config(), 0, grid.generation());
  for (const std::uint32_t status : grid.statuses())
    payload.put<std::uint32_t>(status & kSharedMask);
  putIntentions(payload, intentionsOf(grid));
  return frame(kKindGrid, payload.bytes(), zstd_level);
}

ExplorationGrid decodeGrid(std::span<const std::uint8_t> bytes, const std::string& source,
                           std::uint64_t* sender_generation) {
  const std::vector<std::uint8_t> raw = unframe(bytes, kKindGrid, source);
  ByteReader in(raw, source + " payload");
  const Geometry geometry = getGeometry(in);
  if (geometry.since != 0) in.fail("a whole grid with a since-generation");
  if (std::uint64_t(geometry.num_cells) * 4 > in.remaining()) in.fail("truncated cell statuses");
  GridDelta delta;
  delta.geometry = geometry.config;
  delta.generation = geometry.generation;
  for (std::size_t id = 0; id < geometry.num_cells; ++id)
    if (const std::uint32_t status = getStatus(in); status != 0u)
      delta.cells.push_back({CellId(id), status});
  delta.intentions = getIntentions(in, geometry.num_cells);
  if (in.remaining() != 0) in.fail("trailing bytes after the intentions");
  ExplorationGrid grid(geometry.config);
  (void)applyDelta(grid, delta);
  if (sender_generation) *sender_generation = geometry.generation;
  return grid;
}

std::vector<std::uint8_t> encodeGridDelta(const GridDelta& delta, int zstd_level) {
  ByteWriter payload;
  payload.bytes().reserve(kGeometryBytes + 8 * delta.cells.size() + 8);
  putGeometry(payload, delta.geometry, delta.since_generation, delta.generation);
  payload.put<std::uint32_t>(std::uint32_t(delta.cells.size()));
  std::int64_t previous = -1;
  for (const CellStatus& cell : delta.cells) {
    payload.put<std::uint32_t>(std::uint32_t(std::int64_t(cell.id) - previous));
    previous = cell.id;
  }
  for (const CellStatus& cell : delta.cells) payload.put<std::uint32_t>(cell.status & kSharedMask);
  putIntentions(payload, delta.intentions);
  return frame(kKindDelta, payload.bytes(), zstd_level);
}

GridDelta decodeGridDelta(std::span<const std::uint8_t> bytes, const std::string& source) {
  const std::vector<std::uint8_t> raw = unframe(bytes, kKindDelta, source);
  ByteReader in(raw, source + " payload");
  const Geometry geometry = getGeometry(in);
  GridDelta delta;
  delta.geometry = geometry.config;
  delta.since_generation = geometry.since;
  delta.generation = geometry.generation;
  const std::vector<CellId> ids =
      getIds(in, in.get<std::uint32_t>("cell count"), geometry.num_cells, "cell id");
  delta.cells.reserve(ids.size());
  for (const CellId id : ids) {
    const std::uint32_t status = getStatus(in);
    if (status == 0u) in.fail("delta cell without a shared bit");
    delta.cells.push_back({id, status});
  }
  delta.intentions = getIntentions(in, geometry.num_cells);
  if (in.remaining() != 0) in.fail("trailing bytes after the intentions");
  return delta;
}

}  // namespace hobos::explore
