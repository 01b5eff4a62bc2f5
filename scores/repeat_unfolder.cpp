// Unfolding repeats, endings and jumps into a linear list of measures.
#include "scores/repeat_unfolder.h"

#include <algorithm>
#include <set>

#include "core/error.h"

namespace ph::scores {
namespace {

// Per measure: the ending it lies in and whether that ending is the last of its group.
struct EndingSpan {
  std::vector<int> numbers;  // empty outside endings
  bool last_of_group = false;
  bool ends_here = false;
  int group_max = 0;   // the largest number of the group of endings this one belongs to
  int group_size = 0;  // how many endings that group has
};

std::vector<EndingSpan> FindEndings(const std::vector<MeasureFlow>& flow) {
  const int n = static_cast<int>(flow.size());
  std::vector<EndingSpan> spans(flow.size());
  int previous_end = -2, ordinal = 0;
  std::vector<std::vector<std::pair<int, int>>> groups;  // consecutive endings: (first, last)
  for (int start = 0; start < n; ++start) {
    if (!flow[start].ending_starts) continue;
    // The ending runs to its stop or discontinue; without one (a malformed file), to its
    // first backward repeat, else to the measure before the next ending, else to the end.
    int stop = -1, first_backward = -1, before_next = n - 1;
    for (int j = start; j < n; ++j) {
      if (j > start && flow[j].ending_starts) {
        before_next = j - 1;
        break;
      }
      if (flow[j].ending_ends) {
        stop = j;
        break;
      }
      if (first_backward < 0 && flow[j].repeat_times > 0) first_backward = j;
    }
    const int end = stop >= 0 ? stop : first_backward >= 0 ? first_backward : before_next;
    const bool last = !(end + 1 < n && flow[end + 1].ending_starts);
    // An ending without a number is numbered by its place in its group.
    ordinal = start == previous_end + 1 ? ordinal + 1 : 1;
    previous_end = end;
    const std::vector<int> numbers =
        flow[start].ending.empty() ? std::vector<int>{ordinal} : flow[start].ending;
    for (int k = start; k <= end; ++k) {
      spans[k].numbers = numbers;
      spans[k].last_of_group = last;
    }
    spans[end].ends_here = true;
    if (ordinal == 1) groups.push_back({});
    groups.back().push_back({start, end});
  }
  for (const auto& group : groups) {
    int group_max = 0;
    for (const auto& [a, b] : group) {
      for (int v : spans[a].numbers)
        group_max = std::max(group_max, v);
    }
    for (const auto& [a, b] : group) {
      for (int k = a; k <= b; ++k) {
        spans[k].group_max = group_max;
        spans[k].group_size = static_cast<int>(group.size());
      }
    }
  }
  return spans;
}

int FindTarget(const std::vector<MeasureFlow>& flow, bool segno, const std::string& name) {
  for (std::size_t i = 0; i < flow.size(); ++i) {
    const std::string& mark = segno ? flow[i].segno : flow[i].coda;
    if (!mark.empty() && (mark == name || name.empty() || name == "yes"))
      return static_cast<int>(i);
  }
  // A target named differently from its jump (exporters disagree): take the only one there is.
  int found = -1;
  for (std::size_t i = 0; i < flow.size(); ++i) {
    const std::string& mark = segno ? flow[i].segno : flow[i].coda;
    if (!mark.empty()) {
      if (found >= 0) return -1;
      found = static_cast<int>(i);
    }
  }
  return found;
}

}  // namespace

std::vector<int> MeasuresAsWritten(int count) {
  std::vector<int> order(static_cast<std::size_t>(std::max(0, count)));
  for (int i = 0; i < count; ++i)
    order[i] = i;
  return order;
}

std::vector<int> UnfoldMeasures(const std::vector<MeasureFlow>& flow,
                                std::vector<Warning>* warnings) {
  struct Repeat {
    int start = 0;  // the measure a backward repeat goes back to
    int pass = 1;   // 1 on the first time through
  };
  const int n = static_cast<int>(flow.size());
  const std::vector<EndingSpan> endings = FindEndings(flow);
  const std::size_t cap = static_cast<std::size_t>(kMaxUnfoldFactor) * flow.size() + 16;
  std::vector<int> order;
  std::set<int> jumps_taken;
  std::set<int> spent_repeats;  // bottom-level :| that have had all their passes
  // The bottom entry stands for the piece (or the music after the last finished repeat);
  // nested |: push an entry, finished ones pop it.
  std::vector<Repeat> stack{{0, 1}};
  std::size_t ending_depth = 0;  // the repeat whose passes choose the current ending
  bool after_jump = false;
  bool arrived_by_repeat = false;
  // A finished repeat leaves the stack; repeats nested above it (started in its last
  // ending) stay open. At the bottom, after a :| the start stays: a later :| without its own
  // |: goes back to the latest |: before it, else to the start of the piece (as MuseScore 3
  // plays it). After the last of a group of endings (whose :| may never come: malformed
  // endings), the music after it starts afresh, so the unfolding cannot go round for ever.
  const auto finish = [&](std::size_t depth, int after_endings) {
    if (depth == 0) {
      stack[0].pass = 1;
      if (after_endings >= 0) stack[0].start = after_endings;
    } else if (depth < stack.size()) {
      stack.erase(stack.begin() + static_cast<std::ptrdiff_t>(depth));
    }
  };
  int i = 0;
  while (i >= 0 && i < n) {
    const MeasureFlow& m = flow[i];
    const EndingSpan& e = endings[i];
    // An ending encloses the repeat marks of its first measure: judge it first.
    if (m.ending_starts && !arrived_by_repeat) ending_depth = stack.size() - 1;
    ending_depth = std::min(ending_depth, stack.size() - 1);
    // Going back to the start of a repeat nested in an ending plays that measure again.
    const bool restart = arrived_by_repeat && stack.back().start == i;
    if (!e.numbers.empty() && !restart) {
      const int pass = stack[ending_depth].pass;
      const bool play =
          after_jump ? e.last_of_group
                     : std::find(e.numbers.begin(), e.numbers.end(), pass) != e.numbers.end();
      if (!play) {
        arrived_by_repeat = false;
        ++i;
        continue;
      }
    }
    if (m.repeat_forward && !arrived_by_repeat && !after_jump) {
      // Inside an ending of the enclosing repeat, a |: starts a nested repeat.
      const bool nested = !e.numbers.empty() && ending_depth == stack.size() - 1;
      if (stack.size() == 1 && stack[0].pass == 1 && !nested) {
        stack[0].start = i;
      } else {
        stack.push_back({i, 1});
      }
    }
    arrived_by_repeat = false;
    order.push_back(i);
    if (order.size() > cap) {
      throw Error(m.where, "the repeats and jumps unfold to more than " +
                               std::to_string(kMaxUnfoldFactor) +
                               " times the written measures; check the repeat marks");
    }
    // Backward repeat: go round again while passes remain. One that has had all its passes
    // is not taken again when a later repeat goes back over it (nested ones, whose enclosing
    // ending is played again, are).
    const bool spent = stack.size() == 1 && spent_repeats.count(i) > 0;
    if (m.repeat_times > 0 && !after_jump && !spent) {
      const std::size_t top = stack.size() - 1;
      int times = m.repeat_times;
      // Without `times`, a repeat with endings is played as many times as its endings count
      // (a lone first ending: twice).
      if (!m.repeat_times_given && !e.numbers.empty() && top == ending_depth) {
        times = e.group_size > 1 ? e.group_max
                                 : *std::max_element(e.numbers.begin(), e.numbers.end()) + 1;
      }
      if (stack[top].pass < times) {
        ++stack[top].pass;
        i = stack[top].start;
        arrived_by_repeat = true;
        continue;
      }
      if (top == 0) spent_repeats.insert(i);
      finish(top, -1);
    } else if (e.ends_here && e.last_of_group && !after_jump) {
      finish(ending_depth, i + 1);
    }
    // Jumps at the end of the measure.
    if (after_jump && m.fine) break;
    if (after_jump && !m.tocoda.empty() && !jumps_taken.count(~i)) {
      jumps_taken.insert(~i);
      const int target = FindTarget(flow, false, m.tocoda);
      if (target >= 0) {
        i = target;
        continue;
      }
      if (warnings) {
        warnings->push_back({m.where, "To Coda \"" + m.tocoda + "\" has no coda; ignored"});
      }
    }
    if ((m.dacapo || !m.dalsegno.empty()) && !jumps_taken.count(i)) {
      jumps_taken.insert(i);
      const int target = m.dacapo ? 0 : FindTarget(flow, true, m.dalsegno);
      if (target >= 0) {
        after_jump = true;
        i = target;
        continue;
      }
      if (warnings) {
        warnings->push_back({m.where, "D.S. \"" + m.dalsegno + "\" has no segno; ignored"});
      }
    }
    ++i;
  }
  return order;
}

}  // namespace ph::scores
