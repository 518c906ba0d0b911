#pragma once
/// @file
/// The robot's image memory (the paper's Sec. V-C): the latest camera image of every viewpoint
/// the robot passed, optionally with a history, kept on disk so that past-tense questions can be
/// answered at once. Records live in an SQLite database in WAL mode (MEM.sqlite); images are PNG
/// files named by the SHA-256 of their bytes in the folder beside it (MEM.images/), written to a
/// temporary, flushed and renamed before the record that names them commits, so a crash at any
/// moment leaves only committed records, each naming an existing image. Orphan images (written,
/// record never committed) are swept when a writer opens the memory. Bound to one map by its
/// hash. One writer at a time (a lock file); readers run concurrently with it.
/// Design and format: docs/design/memory.md.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "qaview/base/scene.hpp"
#include "qaview/core/error.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/render/image.hpp"

namespace qaview::memory {

/// A memory of another map than the one it is opened for (the viewpoint ids would mean other
/// poses). where() is `meta.map_hash`.
class ForeignMapError : public FormatError {
public:
  ForeignMapError(std::string path, std::string expected, std::string found)
      : FormatError(std::move(path), "meta.map_hash",
                    "the memory belongs to another map (its hash " + found + ", this map's " + expected + ")"),
        expected_(std::move(expected)),
        found_(std::move(found)) {}
  const std::string& expected() const noexcept { return expected_; }
  const std::string& found() const noexcept { return found_; }

private:
  std::string expected_, found_;
};

/// The map a memory belongs to: the hash of M2D's cells and geometry and of the viewpoints
/// (their ids and poses), and a name for people.
struct MapIdentity {
  std::string hash;  ///< 64 hex digits (SHA-256)
  std::string name;  ///< e.g. the topological map's id
};

/// The identity of a scene's map (map_hash over scene.map and scene.topomap).
MapIdentity map_identity(const base::Scene& scene);

/// Which images are kept besides the latest one of each viewpoint (which is always kept).
struct RetentionOptions {
  bool keep_history = true;      ///< false: only the latest image of each viewpoint
  int per_viewpoint = 20;        ///< images kept per viewpoint, latest included, >= 1
  double max_age_s = 7 * 86400;  ///< older images go (except each viewpoint's latest), seconds, > 0
  Validation validate() const;
};

/// Options of a memory.
struct MemoryOptions {
  RetentionOptions retention;
  /// fsync every image file and its folder before the record commits (survives a power loss, not
  /// only a crash of the process); false is faster and still safe against a killed process.
  bool sync_images = true;
  int png_level = 1;  ///< zlib compression of the stored PNGs, 0-9
  /// libpng's adaptive row filters: smaller files of photographs, about twice the encoding time;
  /// off (unfiltered rows) is the fastest, and as small for the simulated images.
  bool png_filter = false;
  double future_tolerance_s = 300;  ///< a record stamped later than now + this is refused, seconds, >= 0
  int busy_timeout_ms = 5000;       ///< how long a reader or the writer waits for a lock, >= 0
  Validation validate() const;
};

/// What is recorded about one image.
struct Observation {
  std::int64_t id = 0;  ///< the record's id (increasing), 0 before it is recorded
  int viewpoint_id = 0;
  int place_id = 0;
  double viewpoint_x = 0, viewpoint_y = 0, viewpoint_theta = 0;  ///< the viewpoint, map frame (m, rad)
  execution::Pose2D pose;        ///< where the robot was when the image was taken, map frame
  double time = 0;               ///< UNIX seconds (UTC) the image was taken
  double robot_stamp = 0;        ///< the robot clock's stamp of the image, seconds
  std::int64_t m3d_version = 0;  ///< the M3D the robot had then (ImageMemory::m3d_version())
  std::string source;            ///< who recorded it: `task`, `patrol`, `external`, ...
  std::string image;             ///< file name of the image in images_dir() (`<sha256>.png`)
  int width = 0, height = 0;     ///< the image's size, pixels
};

/// A pose of the path the robot drove (for the paper's Fig. 6).
struct TrackPoint {
  double time = 0;  ///< UNIX seconds (UTC)
  execution::Pose2D pose;
};

/// What opening a writer found and mended.
struct OpenReport {
  std::size_t orphans_removed = 0;      ///< image files no record names (a crash before the commit)
  std::size_t temporaries_removed = 0;  ///< half-written image temporaries
  std::size_t missing_images = 0;       ///< records whose image file is gone (should be 0)
  bool created = false;                 ///< the memory was new
};

/// Sizes of a memory.
struct MemoryStats {
  std::size_t records = 0;
  std::size_t viewpoints = 0;   ///< distinct viewpoints with an image
  std::size_t images = 0;       ///< distinct image files
  std::size_t image_bytes = 0;  ///< their total size
  std::size_t database_bytes = 0;
};

/// One memory. Move-only; not thread-safe (one per thread: open another reader).
class ImageMemory {
public:
  /// Opens (creating when absent) the memory at `path` for writing, bound to `map`. Takes the
  /// writer lock (`path` + `.lock`): a second writer gets IoError naming the lock file. Sweeps
  /// orphans and temporaries (open_report()). Throws FormatError naming the file for a file that
  /// is not an SQLite database or not a qaview memory, ForeignMapError for another map's memory,
  /// IoError for a folder it cannot write, InvalidArgument for invalid options.
  static ImageMemory open_writer(const std::filesystem::path& path, const MapIdentity& map,
                                 const MemoryOptions& options = {});
  /// Opens an existing memory read-only (runs concurrently with a writer). `map_hash` empty:
  /// accepts any map (map() says which). Throws IoError for a missing file, FormatError /
  /// ForeignMapError as open_writer.
  static ImageMemory open_reader(const std::filesystem::path& path, const std::string& map_hash,
                                 const MemoryOptions& options = {});

  ImageMemory(ImageMemory&&) noexcept;
  ImageMemory& operator=(ImageMemory&&) noexcept;
  ~ImageMemory();

  /// Records an image: writes it (if no identical one is stored), then commits its record in one
  /// transaction with the retention policy's deletions; returns the record with its id and image
  /// name. The image files the policy released are removed after the commit. Throws
  /// InvalidArgument for a reader, an empty image or a time later than now + future_tolerance_s
  /// (`time`), IoError naming the file when a write fails (disk full, read-only folder): nothing
  /// is committed then and the memory stays as it was.
  Observation record(Observation observation, const render::Image& image);

  /// The latest record of every viewpoint taken at or before `as_of` (UNIX seconds; nullopt:
  /// now), by viewpoint id. Throws InvalidArgument (`at`) for an `as_of` later than now +
  /// future_tolerance_s.
  std::vector<Observation> latest(std::optional<double> as_of = std::nullopt) const;
  /// Every record of one viewpoint, oldest first.
  std::vector<Observation> history(int viewpoint_id) const;
  /// Every record, by id (for tests and tools; a large memory has many).
  std::vector<Observation> all() const;
  /// Appends poses of the path driven (one transaction) and drops those older than the
  /// retention's max_age_s. Throws InvalidArgument for a reader or a time not finite or in the
  /// future, IoError when the write fails.
  void add_track(std::span<const TrackPoint> points);
  /// The path driven up to `as_of` (nullopt: all), oldest first.
  std::vector<TrackPoint> track(std::optional<double> as_of = std::nullopt) const;
  /// The image of a record. Throws IoError naming the file when it is missing, FormatError when
  /// it is not a PNG.
  render::Image load_image(const Observation& observation) const;
  /// The path of a record's image file.
  std::filesystem::path image_path(const Observation& observation) const;

  /// The M3D beside the memory (path + `.m3d.bt`), written by save_m3d(); its version counts the
  /// saves (0: none yet).
  std::filesystem::path m3d_path() const;
  std::int64_t m3d_version() const;
  /// Saves the robot's current M3D atomically and increments m3d_version(). Writer only.
  void save_m3d(const world::VoxelMap& voxels);

  const std::filesystem::path& path() const noexcept;
  std::filesystem::path images_dir() const;
  const MapIdentity& map() const noexcept;
  bool writable() const noexcept;
  const OpenReport& open_report() const noexcept;
  MemoryStats stats() const;
  const MemoryOptions& options() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit ImageMemory(std::unique_ptr<Impl> impl);
};

/// The folder of a memory's images: `MEM.images` beside `MEM.sqlite`.
std::filesystem::path images_dir_of(const std::filesystem::path& memory_path);

/// UNIX seconds (UTC) as ISO 8601 with milliseconds, e.g. `2026-12-16T19:30:00.250Z`.
std::string iso8601(double unix_seconds);
/// Parses ISO 8601 (`YYYY-MM-DDTHH:MM[:SS[.fff]][Z|±HH:MM]`, no zone = UTC) or plain UNIX seconds.
/// Throws InvalidArgument naming `parameter` otherwise.
double parse_time(const std::string& text, const std::string& parameter = "time");
/// The system clock now, UNIX seconds.
double unix_now();

}  // namespace qaview::memory
