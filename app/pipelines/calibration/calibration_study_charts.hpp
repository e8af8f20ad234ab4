#pragma once
// A study's plot, drawn with OpenCV as the evaluation report's (app/pipelines/eval/eval_charts):
// per-object bars of P+/P- under contact and in free space against the goal (leave-one-out,
// unseen), or the contact ratio against the number of paired demos as a curve (labour).
#include <filesystem>

namespace seedumi {

struct StudyResult;

// IoError naming the file when it cannot be written.
void write_study_png(const StudyResult& result, const std::filesystem::path& file);

}  // namespace seedumi
