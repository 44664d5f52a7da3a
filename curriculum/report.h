// Text views of a curriculum for logs and figures: CSV rows of the task-sampling distribution (the
// paper's task x iteration heatmap) and of the per-task reward estimates (per-task reward vs iteration),
// and a one-line summary of the most sampled tasks. Task names come from TaskSpace::task_name().
#pragma once
#include <string>

#include "curriculum/curriculum.h"

namespace curriculum {

// "iteration,stage,<name of task 0>,<name of task 1>,...": names are quoted (they contain spaces)
std::string csv_header(const TaskSpace& space);
// "k,j,c_0,c_1,...": the current distribution, 9 significant digits
std::string distribution_csv_row(const Curriculum& cur);
// "k,j,R_0,R_1,...": the latest stage estimates; an empty field for a task without an estimate
std::string reward_csv_row(const Curriculum& cur);
// "stage 12 (iteration 120): vx[1.0,1.5] L2 p=0.081 R=12.3 score=+0.41; ...": the `top` most probable tasks
std::string summary(const Curriculum& cur, int top = 5);

}  // namespace curriculum
