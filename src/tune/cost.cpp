#include "pbtune/tune/cost.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#include "pbtune/sim/metrics.hpp"
#include "pbtune/sim/simulator.hpp"

namespace pbtune {
namespace {

// A fixed set of worker threads that run the tasks 0..count-1 of one call to Run; the calling
// thread works too. Which thread runs which task does not matter: tasks write only their own
// slot.
class TaskPool {
 public:
  explicit TaskPool(int threads) {
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { Loop(); });
  }
  ~TaskPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
  }
  void Run(int count, const std::function<void(int)>& task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = &task;
      count_ = count;
      next_ = 0;
      done_ = 0;
      ++generation_;
    }
    wake_.notify_all();
    Work();
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return done_ == count_; });
    task_ = nullptr;
    // A task's exception ends the call here, on the calling thread, once every task is done
    // (an exception leaving a worker thread would call std::terminate).
    std::exception_ptr error = std::move(error_);
    error_ = nullptr;
    lock.unlock();
    if (error) std::rethrow_exception(error);
  }

 private:
  void Work() {
    for (;;) {
      const int i = next_.fetch_add(1);
      if (i >= count_) return;
      std::exception_ptr error;
      try {
        (*task_)(i);
      } catch (...) { error = std::current_exception(); }
      std::lock_guard<std::mutex> lock(mutex_);
      if (error && !error_) error_ = error;  // the first one is rethrown by Run
      if (++done_ == count_) finished_.notify_all();
    }
  }
  void Loop() {
    long seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      Work();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int)>* task_{nullptr};
  std::atomic<int> next_{0};
  int count_{0};
  int done_{0};
  long generation_{0};
  bool stop_{false};
  std::exception_ptr error_;
};

// The cost metrics of one run, reduced over the spec's coordinates and the inputs.
std::array<double, kCostMetrics> CostValues(const TuneSpec& spec, const Scenario& sc,
                                            const Metrics& m) {
  std::array<double, kCostMetrics> v{};
  auto at = [&](CostMetric k) -> double& { return v[static_cast<int>(k)]; };
  for (int i : spec.cost_coordinates) {
    const CoordinateMetrics& c = m.coordinates[i];
    at(CostMetric::kSteadyStateError) =
        std::max(at(CostMetric::kSteadyStateError), c.steady_state_error);
    at(CostMetric::kIae) += c.iae;
    if (c.overshoot)
      at(CostMetric::kOvershoot) = std::max(at(CostMetric::kOvershoot), *c.overshoot);
    if (c.step_size > 1e-9) {
      const double ts = c.settling_time ? *c.settling_time : sc.duration - sc.MotionStart();
      at(CostMetric::kSettlingTime) = std::max(at(CostMetric::kSettlingTime), ts);
    }
  }
  for (const InputMetrics& in : m.inputs) {
    at(CostMetric::kSaturation) = std::max(at(CostMetric::kSaturation), in.saturation_fraction);
    at(CostMetric::kInputVariation) += in.final_variation;
  }
  return v;
}

}  // namespace

struct Evaluator::Impl {
  const TuneSpec& spec;
  // The spec's simulation and metrics without what no cost term reads: H_d, the coordinates
  // outside the cost, the actuator work.
  SimOptions simulation;
  MetricSelection selection;
  TaskPool pool;
  std::vector<SimResult> workspace;  // one per task, reused
  std::vector<ScenarioCost> parts;
  std::vector<std::string> failures;
  // The slots (scenario-major, variants inner) in the order the pool hands them out: the longest
  // runs (RK4 steps) first, so that the last task to start is a short one and the calling
  // thread, which always takes the first, starts the longest while a worker wakes up.
  std::vector<int> order;

  Impl(const TuneSpec& s, int threads)
      : spec(s), simulation(s.simulation), pool(std::max(1, threads)),
        workspace(s.scenarios.size() * s.variants.size()), parts(workspace.size()),
        failures(workspace.size()), order(workspace.size()) {
    simulation.record_energy = false;
    selection.coordinates = s.cost_coordinates;
    selection.actuator_work = false;
    const int nv = static_cast<int>(s.variants.size());
    std::vector<double> steps(workspace.size());
    for (std::size_t t = 0; t < workspace.size(); ++t) {
      order[t] = static_cast<int>(t);
      steps[t] = EstimateWork(s.scenarios[t / nv].scenario, simulation).steps;
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return steps[a] > steps[b]; });
  }
};

Evaluator::Evaluator(const TuneSpec& spec, int threads)
    : impl_(std::make_unique<Impl>(spec, threads)) {}
Evaluator::~Evaluator() = default;

int Evaluator::Simulations() const { return static_cast<int>(impl_->workspace.size()); }

Evaluation Evaluator::Evaluate(const Controller& controller) {
  Impl& im = *impl_;
  const TuneSpec& spec = im.spec;
  const int nv = static_cast<int>(spec.variants.size());
  im.pool.Run(static_cast<int>(im.workspace.size()), [&](int next) {
    const int task = im.order[next];  // the slot this task fills
    const TuneScenario& ts = spec.scenarios[task / nv];
    const PlantVariant& pv = spec.variants[task % nv];
    SimResult& r = im.workspace[task];
    Simulate(pv.plant, controller, ts.scenario, im.simulation, r);
    ScenarioCost& part = im.parts[task];
    part.scenario = ts.scenario.name;
    part.variant = pv.name;
    part.weight = ts.weight * pv.weight;
    im.failures[task].clear();
    part.values = {}, part.terms = {}, part.total = 0.0;
    if (!r.summary.usable()) {
      im.failures[task] =
          "scenario " + ts.scenario.name + " on " + pv.name + ": " + r.summary.message;
      return;
    }
    const Metrics m = ComputeMetrics(pv.plant, ts.scenario, r, spec.metrics, im.selection);
    part.values = CostValues(spec, ts.scenario, m);
    part.total = 0.0;
    for (int k = 0; k < kCostMetrics; ++k) {
      part.terms[k] = spec.terms[k].weight * part.values[k] / spec.terms[k].scale;
      part.total += part.terms[k];
    }
    part.total *= part.weight;
  });
  Evaluation e;
  for (std::size_t t = 0; t < im.parts.size(); ++t) {
    if (!im.failures[t].empty() && e.ok) e.ok = false, e.message = im.failures[t];
    e.cost += im.parts[t].total;  // fixed order: the same sum for any number of threads
  }
  e.parts = im.parts;
  if (!e.ok) e.cost = std::numeric_limits<double>::infinity();
  for (const Requirement& r : spec.requirements) {
    double worst = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < nv; ++v) {
      const ScenarioCost& p = im.parts[r.scenario * nv + v];
      worst = std::max(worst, p.values[static_cast<int>(r.metric)] / r.bound - 1.0);
    }
    e.requirement_values.push_back(e.ok ? worst : std::numeric_limits<double>::infinity());
  }
  return e;
}

}  // namespace pbtune
