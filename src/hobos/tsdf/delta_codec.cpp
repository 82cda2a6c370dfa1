#include "hobos/tsdf/delta_codec.h"

#include <zstd.h>

#include <cmath>
#include <cstring>
#include <unordered_set>

#include "hobos/core/bytes.h"
#include "hobos/core/crc32.h"

namespace hobos::tsdf {
namespace {

constexpr std::string_view kMagic = "HOBD";
constexpr std::uint16_t kVersion = 1;
constexpr int kMaxBlockCoordinate = 1 << 20;  // about +-8 km at 1 cm voxels
constexpr std::size_t kBlockRecordBytes =
    3 * sizeof(std::int32_t) + sizeof(Voxel) * kVoxelsPerBlock;
constexpr std::size_t kPayloadHeaderBytes = 4 + 2 + 2 + 8 + 8 + 4 + 4;

void putIndex(ByteWriter& out, const BlockIndex& index) {
  out.put<std::int32_t>(index.x());
  out.put<std::int32_t>(index.y());
  out.put<std::int32_t>(index.z());
}

BlockIndex getIndex(ByteReader& in) {
  BlockIndex index;  // read one by one: argument evaluation order is unspecified
  for (int axis = 0; axis < 3; ++axis) index[axis] = in.get<std::int32_t>("block index");
  if ((index.array().abs() >= kMaxBlockCoordinate).any()) in.fail("block index out of range");
  return index;
}

}  // namespace

LayerDelta collectDelta(const TsdfLayer& layer, std::uint64_t since_generation) {
  LayerDelta delta;
  delta.voxel_size_m = layer.voxelSize();
  delta.since_generation = since_generation;
  delta.generation = layer.generation();
  delta.removed = layer.blocksRemovedSince(since_generation);
  for (const BlockIndex& index : layer.blocksChangedSince(since_generation))
    delta.blocks.emplace_back(index, *layer.findBlock(index));
  return delta;
}

std::vector<std::uint8_t> encodeDelta(const LayerDelta& delta, int zstd_level) {
  ByteWriter payload;
  payload.bytes().reserve(kPayloadHeaderBytes + delta.removed.size() * 12 +
                          delta.blocks.size() * kBlockRecordBytes);
  payload.put<float>(delta.voxel_size_m);
  payload.put<std::uint16_t>(kBlockVoxels);
  payload.put<std::uint16_t>(0);
  payload.put<std::uint64_t>(delta.since_generation);
  payload.put<std::uint64_t>(delta.generation);
  payload.put<std::uint32_t>(std::uint32_t(delta.removed.size()));
  payload.put<std::uint32_t>(std::uint32_t(delta.blocks.size()));
  for (const BlockIndex& index : delta.removed) putIndex(payload, index);
  for (const auto& [index, block] : delta.blocks) {
    putIndex(payload, index);
    payload.put(block.voxels);
  }

  const std::vector<std::uint8_t>& raw = payload.bytes();
  ByteWriter out;
  out.putMagic(kMagic);
  out.put<std::uint16_t>(kVersion);
  out.put<std::uint16_t>(0);
  out.put<std::uint64_t>(raw.size());
  out.put<std::uint32_t>(0);  // crc32 of the zstd frame, filled in below
  std::vector<std::uint8_t>& bytes = out.bytes();
  const std::size_t header = bytes.size();
  bytes.resize(header + ZSTD_compressBound(raw.size()));

  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, zstd_level);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 1);
  const std::size_t written =
      ZSTD_compress2(cctx, bytes.data() + header, bytes.size() - header, raw.data(), raw.size());
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(written)) throw std::runtime_error(ZSTD_getErrorName(written));
  bytes.resize(header + written);
  // zstd's own checksum covers the decompressed bytes only; this one catches any damage.
  const std::uint32_t crc = crc32(std::span(bytes).subspan(header));
  std::memcpy(bytes.data() + header - sizeof(crc), &crc, sizeof(crc));
  return std::move(bytes);
}

std::vector<std::uint8_t> encodeDelta(const TsdfLayer& layer, std::uint64_t since_generation,
                                      int zstd_level) {
  return encodeDelta(collectDelta(layer, since_generation), zstd_level);
}

LayerDelta decodeDelta(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader frame(bytes, source);
  frame.expectMagic(kMagic, "HOBOS TSDF delta");
  if (const auto version = frame.get<std::uint16_t>("version"); version != kVersion)
    frame.fail("unsupported delta version " + std::to_string(version));
  if (frame.get<std::uint16_t>("reserved") != 0) frame.fail("reserved field is not zero");
  const auto raw_size = frame.get<std::uint64_t>("payload size");
  const auto crc = frame.get<std::uint32_t>("checksum");
  const std::span<const std::uint8_t> compressed = frame.take(frame.remaining(), "payload");
  if (crc32(compressed) != crc) frame.fail("checksum mismatch, the delta is damaged");

  // The declared size must match the zstd frame's own, so no size is trusted blindly.
  const unsigned long long frame_size =
      ZSTD_getFrameContentSize(compressed.data(), compressed.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR || frame_size == ZSTD_CONTENTSIZE_UNKNOWN)
    frame.fail("compressed payload is not a valid zstd frame");
  if (frame_size != raw_size) frame.fail("payload size does not match the compressed frame");
  if (raw_size < kPayloadHeaderBytes || raw_size > (std::uint64_t{1} << 32))
    frame.fail("implausible payload size " + std::to_string(raw_size));
  std::vector<std::uint8_t> raw(raw_size);
  const std::size_t got =
      ZSTD_decompress(raw.data(), raw.size(), compressed.data(), compressed.size());
  if (ZSTD_isError(got))
    frame.fail(std::string("corrupt compressed payload: ") + ZSTD_getErrorName(got));
  if (got != raw_size) frame.fail("payload shorter than declared");

  ByteReader in(raw, source + " payload");
  LayerDelta delta;
  delta.voxel_size_m = in.get<float>("voxel size");
  if (!(delta.voxel_size_m > 0.0f) || !std::isfinite(delta.voxel_size_m))
    in.fail("invalid voxel size");
  if (in.get<std::uint16_t>("block size") != kBlockVoxels) in.fail("block size is not 8");
  if (in.get<std::uint16_t>("reserved") != 0) in.fail("reserved field is not zero");
  delta.since_generation = in.get<std::uint64_t>("since generation");
  delta.generation = in.get<std::uint64_t>("generation");
  if (delta.generation < delta.since_generation) in.fail("generation precedes since-generation");
  const auto num_removed = in.get<std::uint32_t>("removed count");
  const auto num_blocks = in.get<std::uint32_t>("block count");
  if (in.remaining() !=
      std::uint64_t{num_removed} * 12 + std::uint64_t{num_blocks} * kBlockRecordBytes)
    in.fail("payload size does not match its block counts");

  std::unordered_set<BlockIndex, BlockIndexHash> seen;
  delta.removed.reserve(num_removed);
  for (std::uint32_t i = 0; i < num_removed; ++i) {
    delta.removed.push_back(getIndex(in));
    if (!seen.insert(delta.removed.back()).second) in.fail("block listed twice");
  }
  delta.blocks.resize(num_blocks);
  for (auto& [index, block] : delta.blocks) {
    index = getIndex(in);
    if (!seen.insert(index).second) in.fail("block listed twice");
    block.voxels = in.get<decltype(block.voxels)>("voxels");
    for (const Voxel& v : block.voxels)
      if (!std::isfinite(v.distance_m) || !std::isfinite(v.weight) || v.weight < 0.0f)
        in.fail("voxel with a non-finite distance or an invalid weight");
  }
  return delta;
}

void applyDelta(TsdfLayer& layer, const LayerDelta& delta) {
  if (delta.voxel_size_m != layer.voxelSize())
    throw InputError("delta voxel size " + std::to_string(delta.voxel_size_m) +
                     " m does not match the layer's " + std::to_string(layer.voxelSize()) + " m");
  layer.beginChange();
  for (const BlockIndex& index : delta.removed) layer.removeBlock(index);
  for (const auto& [index, block] : delta.blocks)
    layer.insertBlock(index, std::make_unique<Block>(block));
}

void applyDelta(TsdfLayer& layer, std::span<const std::uint8_t> bytes, const std::string& source) {
  applyDelta(layer, decodeDelta(bytes, source));
}

}  // namespace hobos::tsdf
