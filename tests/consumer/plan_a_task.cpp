// Reads a task file, plans and checks it: plan_a_task TASK prints the duration and the verdict;
// exit 0 feasible, 1 infeasible, 2 bad input.
#include <cstdio>
#include <exception>

#include "scarasim/app/run.hpp"
#include "scarasim/io/task_file.hpp"

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    try {
        const scarasim::Task task = scarasim::load_task(argv[1]);
        const scarasim::RobotModel model(task.robot);
        const scarasim::TaskPlan plan = scarasim::plan_task(task, model);
        std::printf("duration %.17g s, %s\n", plan.report.metrics.duration, plan.report.feasible() ? "feasible" : "infeasible");
        return plan.report.feasible() ? 0 : 1;
    } catch (...) {
        const scarasim::ErrorOutcome o = scarasim::outcome_of(std::current_exception());
        std::fprintf(stderr, "%s\n", o.message.c_str());
        return o.exit_code;
    }
}
