#include "synth/composite_scene.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "synth/composite_internal.h"

namespace vidx {
namespace composite {

std::string FormatNumber(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

}  // namespace composite

namespace {

using composite::FormatNumber;
using composite::kStandLabel;

// Splits on `sep` and trims blanks.
std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const size_t b = item.find_first_not_of(" \t\r\n");
    const size_t e = item.find_last_not_of(" \t\r\n");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  try {
    size_t used = 0;
    *v = std::stod(s, &used);
    return used == s.size() && std::isfinite(*v);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

StatusOr<std::vector<CompositePerson>> ParseCompositePeople(const std::string& text) {
  std::vector<CompositePerson> people;
  const std::vector<std::string> persons = Split(text, ';');
  for (size_t i = 0; i < persons.size(); ++i) {
    if (persons[i].empty()) continue;
    const std::string where = "person " + std::to_string(people.size() + 1) + " ('" + persons[i] + "')";
    const size_t colon = persons[i].find(':');
    if (colon == std::string::npos)
      return Status::InvalidArgument(where + ": expected '<left|right> <start_s> <foot_row_px>: ...'");
    std::istringstream head(persons[i].substr(0, colon));
    std::string side, start, row, extra;
    head >> side >> start >> row;
    CompositePerson p;
    if (side != "left" && side != "right")
      return Status::InvalidArgument(where + ": side must be left or right, not '" + side + "'");
    p.enter_from_left = side == "left";
    if (!ParseDouble(start, &p.start_s)) return Status::InvalidArgument(where + ": bad start_s '" + start + "'");
    if (!ParseDouble(row, &p.foot_row_px)) return Status::InvalidArgument(where + ": bad foot_row_px '" + row + "'");
    if (head >> extra) return Status::InvalidArgument(where + ": unexpected '" + extra + "' before ':'");
    for (const std::string& item : Split(persons[i].substr(colon + 1), ',')) {
      std::istringstream is(item);
      CompositeAction a;
      std::string seconds;
      is >> a.label >> seconds;
      if (a.label.empty() || !ParseDouble(seconds, &a.duration_s) || (is >> extra)) {
        return Status::InvalidArgument(where + ": expected '<label> <seconds>', got '" + item + "'");
      }
      p.actions.push_back(a);
    }
    people.push_back(p);
  }
  return people;
}

std::string FormatCompositePeople(const std::vector<CompositePerson>& people) {
  std::string out;
  for (size_t i = 0; i < people.size(); ++i) {
    const CompositePerson& p = people[i];
    if (i > 0) out += "; ";
    out += std::string(p.enter_from_left ? "left " : "right ") + FormatNumber(p.start_s) + " " +
           FormatNumber(p.foot_row_px) + ":";
    for (size_t j = 0; j < p.actions.size(); ++j) {
      out += (j > 0 ? ", " : " ") + p.actions[j].label + " " + FormatNumber(p.actions[j].duration_s);
    }
  }
  return out;
}

Status CompositeSceneOptions::Validate() const {
  if (image_width_px < 64 || image_width_px > 4096)
    return Status::InvalidArgument("image_width_px must be in [64, 4096]");
  if (image_height_px < 64 || image_height_px > 4096)
    return Status::InvalidArgument("image_height_px must be in [64, 4096]");
  if (!(fps >= 1 && fps <= 120)) return Status::InvalidArgument("fps must be in [1, 120]");
  if (!(far_row_px < near_row_px)) return Status::InvalidArgument("far_row_px must be < near_row_px");
  if (!(far_height_px >= 8 && near_height_px >= 8 && far_height_px <= 4.0 * image_height_px &&
        near_height_px <= 4.0 * image_height_px)) {
    return Status::InvalidArgument("far_height_px and near_height_px must be in [8, 4 * image_height_px]");
  }
  if (!(blend_s >= 0 && blend_s <= 2)) return Status::InvalidArgument("blend_s must be in [0, 2]");
  if (!(take_trim_s >= 0 && take_trim_s <= 5)) return Status::InvalidArgument("take_trim_s must be in [0, 5]");
  if (!(in_place_max_displacement_cm >= 0)) return Status::InvalidArgument("in_place_max_displacement_cm must be >= 0");
  if (!(gesture_active_share >= 0 && gesture_active_share <= 1)) {
    return Status::InvalidArgument("gesture_active_share must be in [0, 1]");
  }
  if (!(gesture_min_loop_s >= 0 && gesture_min_loop_s <= 10)) {
    return Status::InvalidArgument("gesture_min_loop_s must be in [0, 10]");
  }
  if (!(gesture_min_motion_cm_s >= 0)) return Status::InvalidArgument("gesture_min_motion_cm_s must be >= 0");
  if (!(min_visible_fraction > 0 && min_visible_fraction <= 1))
    return Status::InvalidArgument("min_visible_fraction must be in (0, 1]");
  if (!(max_exit_s > 0 && max_exit_s <= 600)) return Status::InvalidArgument("max_exit_s must be in (0, 600]");
  if (!(tail_s >= 0 && tail_s <= 60)) return Status::InvalidArgument("tail_s must be in [0, 60]");
  if (!(min_contrast_gray >= 0 && min_contrast_gray <= 200))
    return Status::InvalidArgument("min_contrast_gray must be in [0, 200]");
  if (!(noise_sigma_gray >= 0 && noise_sigma_gray <= 50))
    return Status::InvalidArgument("noise_sigma_gray must be in [0, 50]");
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 10)) return Status::InvalidArgument("blur_sigma_px must be in [0, 10]");
  if (!(far_limb_shade >= 0 && far_limb_shade < 1)) return Status::InvalidArgument("far_limb_shade must be in [0, 1)");
  VIDX_RETURN_IF_ERROR(appearance.Validate());
  auto parsed = ParseCompositePeople(people);
  if (!parsed.ok()) return Status::InvalidArgument("people: " + parsed.status().message());
  if (parsed->empty()) return Status::InvalidArgument("people: at least one person is needed");
  for (size_t i = 0; i < parsed->size(); ++i) {
    const CompositePerson& p = (*parsed)[i];
    const std::string where = "people: person " + std::to_string(i + 1);
    if (!(p.start_s >= 0)) return Status::InvalidArgument(where + ": start_s must be >= 0");
    if (!(p.foot_row_px > 0 && p.foot_row_px <= image_height_px)) {
      return Status::InvalidArgument(where + ": foot_row_px must be in (0, image_height_px]");
    }
    if (p.actions.empty()) return Status::InvalidArgument(where + ": no actions");
    for (const CompositeAction& a : p.actions) {
      if (!(a.duration_s > 0 && a.duration_s <= 600)) {
        return Status::InvalidArgument(where + ": action '" + a.label + "' needs a duration in (0, 600] s");
      }
    }
    if (p.actions.front().label == kStandLabel) {
      return Status::InvalidArgument(where + ": the first action must be a travelling one (the person walks in)");
    }
  }
  return Status::Ok();
}

std::vector<CompositeSceneOptions> MakeDefaultCompositeSet(uint64_t seed, std::vector<std::string>* names) {
  // A person h px tall walks about 0.8 h px/s and runs about 1.8 h px/s (the
  // 768-px frame is 5.4 h to 7.4 h wide at rows 560 to 380); the listed
  // travel stays under about 70% of the width so that every action is in
  // view whatever the take's pace, and the exit extends the last action.
  const char* const kPeople[] = {
      "left 1 470: walk 3, wave-right-hand 5, walk 1.5, run 0.8; "
      "right 2 420: walk 4, bow 4, walk 1; "
      "left 9 540: run 2, raise-up-both-hands 3, walk 1",
      "right 1 500: walk 4, wave-both-hands 4, walk-back 1.5, walk 1; "
      "left 2 440: walk 5, standing 3, walk 1; "
      "right 10 380: run 2, wave-right-hand 4, run 1; "
      "left 13 480: walk 3, bow 3, walk 1",
      "left 1 430: run 1.8, bow 3, walk 2, raise-up-both-hands 3, walk 1; "
      "right 1.5 480: walk 3.5, wave-right-hand 4, run 1; "
      "left 6 530: walk 3, wave-both-hands 4, walk 1; "
      "right 12 400: walk 4, standing 2, walk 1",
      "right 1 450: walk 3, raise-up-both-hands 3, walk 2, wave-both-hands 4, run 1; "
      "left 1 520: walk 2.5, bow 3, run 1; "
      "left 8 390: walk 4, wave-right-hand 4, walk 1; "
      "right 9 560: run 1.8, standing 2, walk 1",
  };
  std::vector<CompositeSceneOptions> out;
  if (names) names->clear();
  for (int i = 0; i < 4; ++i) {
    CompositeSceneOptions o;
    o.people = kPeople[i];
    o.seed = seed * 1000 + i + 1;
    out.push_back(o);
    if (names) names->push_back("composite-" + std::to_string(i + 1));
  }
  return out;
}

}  // namespace vidx
