#pragma once
/// @file
/// The CSV outputs of a run (docs/interfaces.md): detections.csv, tracks.csv,
/// commands.csv, written by replay, sim and capture alike; plus health.csv
/// (frame,t_s,counter_id,counter,value; the name from fw::kHealthCounters) and events.csv (frame,t_s,severity,text).
/// Floats are written with 9 significant digits, so a float read back is the same float.

#include <cstdint>
#include <cstdio>
#include <string>

#include "avoidance/command.hpp"
#include "dsp/detection.hpp"
#include "firmware/log/log_records.hpp"
#include "tracking/track.hpp"

namespace radavoid::tools {

class RunWriter {
 public:
  RunWriter() = default;
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;
  ~RunWriter();

  /// Creates `dir` if needed and the three files with their header rows.
  /// Returns false with `error` naming the file and the reason.
  bool open(const std::string& dir, std::string& error);
  void detections(const dsp::DetectionList& list);
  void tracks(std::uint32_t frame, const tracking::TrackList& list);
  /// rc_count == 0: not streaming (empty rc columns).
  void command(std::uint32_t frame, const fw::log::CommandRecord& record);
  void health(const fw::log::RecordHeader& header, const fw::log::HealthRecord& record);
  void event(const fw::log::RecordHeader& header, const fw::log::EventRecord& record);
  /// Flushes and closes; false when a write failed (disk full, ...).
  bool close(std::string& error);

  [[nodiscard]] std::uint64_t rows() const { return rows_; }

 private:
  std::FILE* detections_ = nullptr;
  std::FILE* tracks_ = nullptr;
  std::FILE* commands_ = nullptr;
  std::FILE* health_ = nullptr;
  std::FILE* events_ = nullptr;
  std::string dir_;
  std::uint64_t rows_ = 0;
};

/// Largest standard deviation of a 2x2 position covariance (sqrt of its
/// largest eigenvalue), the `pos_sigma_m` column.
double position_sigma_m(const float cov[2][2]);

}  // namespace radavoid::tools
