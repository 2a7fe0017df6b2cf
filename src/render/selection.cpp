#include "render/selection.h"

#include "core/error.h"
#include "core/parallel.h"
#include "core/strings.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <sstream>
#include <vector>

namespace tubule {

bool Selection::matches(const Frame& f, std::size_t k, int pf_count) const {
  if (!active) return false;
  if (subunit && f.subunit[k] != *subunit) return false;
  if (nucleotide && f.nucleotide[k] != *nucleotide) return false;
  if (phase && f.phase[k] != *phase) return false;
  if (pf >= 0 && f.pf[k] != pf) return false;
  if (mt >= 0 && f.mt[k] != mt) return false;
  if (row >= 0 && f.row[k] != row) return false;
  if (seam && !(f.pf[k] >= 0 && (f.pf[k] == 0 || f.pf[k] == pf_count - 1))) return false;
  return true;
}

std::vector<int> protofilament_counts(const Frame& f) {
  // Per piece of the frame in parallel, then the largest of the pieces' counts (a maximum: the same
  // result in any order); a deferred run of whole rows has all its microtubule's protofilaments.
  const auto pieces = explicit_pieces(f, std::size_t{1} << 18);
  std::vector<std::vector<int>> counts(pieces.size() + 1);
  parallel_for(pieces.size(), 1, [&](std::size_t c0, std::size_t c1) {
    for (std::size_t c = c0; c < c1; ++c) {
      std::vector<int>& count = counts[c];
      for (std::size_t k = pieces[c].first; k < pieces[c].second; ++k) {
        if (f.mt[k] < 0) continue;
        auto mt = static_cast<std::size_t>(f.mt[k]);
        if (mt >= count.size()) count.resize(mt + 1, 0);
        count[mt] = std::max(count[mt], f.pf[k] + 1);
      }
    }
  });
  for (const DeferredRun& r : f.deferred) {
    std::vector<int>& count = counts.back();
    auto mt = static_cast<std::size_t>(r.source->microtubule());
    if (mt >= count.size()) count.resize(mt + 1, 0);
    count[mt] = std::max(count[mt], r.source->protofilaments());
  }
  std::vector<int> all;
  for (const std::vector<int>& count : counts) {
    if (count.size() > all.size()) all.resize(count.size(), 0);
    for (std::size_t mt = 0; mt < count.size(); ++mt) all[mt] = std::max(all[mt], count[mt]);
  }
  return all;
}

std::vector<std::size_t> matching(const Selection& s, const Frame& f) {
  TUBULE_CHECK(f.complete());
  std::vector<int> pf_count = protofilament_counts(f);
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (s.matches(f, k, f.mt[k] >= 0 ? pf_count[static_cast<std::size_t>(f.mt[k])] : 0)) out.push_back(k);
  return out;
}

Selection parse_selection(const std::string& text, const std::string& where) {
  Selection s;
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) {
    for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    words.push_back(w);
  }
  auto fail = [&](const std::string& msg) {
    return InputError({}, fmt::format("{}{}", where.empty() ? "" : where + ": ", msg));
  };
  static const std::vector<std::string> known = {"alpha", "beta", "gtp", "gdp", "free", "cap", "assembled",
                                                 "seam", "protofilament", "pf", "mt", "row"};
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::string& w = words[i];
    s.active = true;
    if (w == "alpha") s.subunit = Subunit::Alpha;
    else if (w == "beta") s.subunit = Subunit::Beta;
    else if (w == "gtp") s.nucleotide = Nucleotide::Gtp;
    else if (w == "gdp") s.nucleotide = Nucleotide::Gdp;
    else if (w == "free") s.phase = Phase::Free;
    else if (w == "cap") s.phase = Phase::Cap;
    else if (w == "assembled") s.phase = Phase::Assembled;
    else if (w == "seam") s.seam = true;
    else if (w == "protofilament" || w == "pf" || w == "mt" || w == "row") {
      int value = -1;
      const std::string* next = i + 1 < words.size() ? &words[i + 1] : nullptr;
      const auto r = next ? std::from_chars(next->data(), next->data() + next->size(), value) : std::from_chars_result{};
      if (!next || r.ec != std::errc() || r.ptr != next->data() + next->size() || value < 0)  // "pf 3x" is no number
        throw fail(fmt::format("selection \"{}\": '{}' needs a number after it (e.g. \"{} 3\")", text, w, w));
      ++i;
      (w == "mt" ? s.mt : w == "row" ? s.row : s.pf) = value;
    } else {
      std::string hint = closest_match(w, known);
      throw fail(fmt::format("selection \"{}\": unknown word '{}'{}; use alpha, beta, gtp, gdp, free, cap, assembled, "
                             "seam, protofilament N, mt N, row N",
                             text, w, hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint)));
    }
  }
  return s;
}

}  // namespace tubule
