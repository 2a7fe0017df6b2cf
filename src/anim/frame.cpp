#include "anim/frame.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>

namespace tubule {

std::string_view phase_name(Phase p) {
  switch (p) {
    case Phase::Free: return "free";
    case Phase::Cap: return "cap";
    case Phase::Assembled: return "assembled";
  }
  return "free";
}

std::string_view nucleotide_name(Nucleotide n) {
  switch (n) {
    case Nucleotide::None: return "none";
    case Nucleotide::Gtp: return "gtp";
    case Nucleotide::Gdp: return "gdp";
  }
  return "none";
}

std::string_view subunit_name(Subunit s) {
  switch (s) {
    case Subunit::None: return "none";
    case Subunit::Alpha: return "alpha";
    case Subunit::Beta: return "beta";
  }
  return "none";
}

void Frame::drop_deferred_beyond(std::size_t n) {
  while (!deferred.empty() && deferred.back().begin + deferred.back().count > n) deferred.pop_back();
}

void Frame::resize(std::size_t n, bool with_velocity) {
  drop_deferred_beyond(n);
  for (auto* v : {&px, &py, &pz, &qw, &qx, &qy, &qz}) v->resize(n, 0.0f);
  for (auto* v : {&vx, &vy, &vz}) v->resize(with_velocity ? n : 0, 0.0f);
  template_id.resize(n, 0);
  phase.resize(n, Phase::Free);
  nucleotide.resize(n, Nucleotide::None);
  mt.resize(n, -1);
  pf.resize(n, -1);
  row.resize(n, -1);
  subunit.resize(n, Subunit::None);
}

void Frame::resize_for_overwrite(std::size_t n, bool with_velocity) {
  drop_deferred_beyond(n);
  for (auto* v : {&px, &py, &pz, &qw, &qx, &qy, &qz}) v->resize(n);
  for (auto* v : {&vx, &vy, &vz}) v->resize(with_velocity ? n : 0);
  template_id.resize(n);
  phase.resize(n);
  nucleotide.resize(n);
  mt.resize(n);
  pf.resize(n);
  row.resize(n);
  subunit.resize(n);
}

void Frame::reserve(std::size_t n) {
  for (auto* v : {&px, &py, &pz, &qw, &qx, &qy, &qz}) v->reserve(n);
  template_id.reserve(n);
  phase.reserve(n);
  nucleotide.reserve(n);
  mt.reserve(n);
  pf.reserve(n);
  row.reserve(n);
  subunit.reserve(n);
}

bool Frame::complete() const {
  for (const DeferredRun& r : deferred)
    for (std::size_t w = 0; w < r.written.size(); ++w) {
      std::size_t bits = std::min<std::size_t>(64, r.count - 64 * w);
      if (r.written[w] != (bits == 64 ? ~0ull : (1ull << bits) - 1)) return false;
    }
  return true;
}

void Frame::materialize(std::span<const std::pair<std::size_t, std::size_t>> ranges) {
  if (deferred.empty()) return;
  // The unwritten pieces of the ranges, each within one run, marked written here (serially) and then
  // written in parallel: disjoint, so no two threads write one instance.
  struct Piece {
    const DeferredRun* run;
    std::size_t begin, end;
  };
  std::vector<std::pair<std::size_t, std::size_t>> sorted(ranges.begin(), ranges.end());
  std::sort(sorted.begin(), sorted.end());
  std::vector<Piece> pieces;
  auto r = deferred.begin();
  for (auto [b, e] : sorted) {
    e = std::min(e, size());
    while (r != deferred.end() && r->begin + r->count <= b) ++r;
    for (auto q = r; q != deferred.end() && q->begin < e; ++q) {
      // Bit i of word w: run instance 64 w + i; whole words at a time where they can be.
      std::size_t i = std::max(b, q->begin) - q->begin, end = std::min(e, q->begin + q->count) - q->begin;
      auto written = [&](std::size_t j) { return q->is_written(q->begin + j); };
      while (i < end) {
        if ((i & 63) == 0 && i + 64 <= end && q->written[i >> 6] == ~0ull) {
          i += 64;
          continue;
        }
        if (written(i)) {
          ++i;
          continue;
        }
        std::size_t start = i;
        while (i < end && !written(i)) {
          if ((i & 63) == 0 && i + 64 <= end && q->written[i >> 6] == 0) {
            q->written[i >> 6] = ~0ull;
            i += 64;
          } else {
            q->written[i >> 6] |= 1ull << (i & 63);
            ++i;
          }
        }
        pieces.push_back({&*q, q->begin + start, q->begin + i});
      }
    }
  }
  parallel_for(pieces.size(), 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Piece& p = pieces[i];
      p.run->source->write(p.begin - p.run->begin, p.end - p.begin, *this, p.begin);
    }
  });
  // The runs stay, even when all written: a reader (the renderer) may hold indices into them.
}

void Frame::materialize() {
  std::pair<std::size_t, std::size_t> all{0, size()};
  materialize({&all, 1});
  deferred.clear();
}

void copy_instance(const Frame& from, std::size_t k, Frame& to, std::size_t i) {
  to.set_transform(i, from.transform(k));
  if (!to.vx.empty() && !from.vx.empty()) to.vx[i] = from.vx[k], to.vy[i] = from.vy[k], to.vz[i] = from.vz[k];
  to.template_id[i] = from.template_id[k];
  to.phase[i] = from.phase[k];
  to.nucleotide[i] = from.nucleotide[k];
  to.mt[i] = from.mt[k];
  to.pf[i] = from.pf[k];
  to.row[i] = from.row[k];
  to.subunit[i] = from.subunit[k];
}

std::vector<std::pair<std::size_t, std::size_t>> explicit_pieces(const Frame& f, std::size_t max_length) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  auto add = [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; k += max_length) out.push_back({k, std::min(e, k + max_length)});
  };
  std::size_t k = 0;
  for (const DeferredRun& r : f.deferred) {
    add(k, r.begin);
    k = r.begin + r.count;
  }
  add(k, f.size());
  return out;
}

Frame subset(const Frame& f, std::span<const std::size_t> keep) {
  TUBULE_CHECK(f.complete());
  Frame out;
  out.time_s = f.time_s;
  bool velocity = !f.vx.empty();
  out.resize(keep.size(), velocity);
  auto copy = [&](const auto& from, auto& to) {
    for (std::size_t j = 0; j < keep.size(); ++j) to[j] = from[keep[j]];
  };
  copy(f.px, out.px), copy(f.py, out.py), copy(f.pz, out.pz);
  copy(f.qw, out.qw), copy(f.qx, out.qx), copy(f.qy, out.qy), copy(f.qz, out.qz);
  if (velocity) copy(f.vx, out.vx), copy(f.vy, out.vy), copy(f.vz, out.vz);
  copy(f.template_id, out.template_id), copy(f.phase, out.phase), copy(f.nucleotide, out.nucleotide);
  copy(f.mt, out.mt), copy(f.pf, out.pf), copy(f.row, out.row), copy(f.subunit, out.subunit);
  return out;
}

void append(Frame& to, const Frame& from) {
  TUBULE_CHECK(to.complete() && from.complete());
  bool velocity = !to.vx.empty() && !from.vx.empty();
  auto add = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  add(to.px, from.px), add(to.py, from.py), add(to.pz, from.pz);
  add(to.qw, from.qw), add(to.qx, from.qx), add(to.qy, from.qy), add(to.qz, from.qz);
  if (velocity) {
    add(to.vx, from.vx), add(to.vy, from.vy), add(to.vz, from.vz);
  } else {
    to.vx.clear(), to.vy.clear(), to.vz.clear();
  }
  add(to.template_id, from.template_id), add(to.phase, from.phase), add(to.nucleotide, from.nucleotide);
  add(to.mt, from.mt), add(to.pf, from.pf), add(to.row, from.row), add(to.subunit, from.subunit);
}

}  // namespace tubule
