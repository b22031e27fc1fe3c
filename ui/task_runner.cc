#include "ui/task_runner.h"

#include <algorithm>
#include <exception>

#include "ui/app_commands.h"

namespace panopose::ui {

void TaskContext::SetProgress(float fraction, std::string detail) {
  std::lock_guard<std::mutex> lock(mutex_);
  progress_ = std::clamp(fraction, 0.f, 1.f);
  detail_ = std::move(detail);
}

TaskRunner::TaskRunner(int workers) {
  for (int i = 0; i < std::max(1, workers); ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

TaskRunner::~TaskRunner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    for (auto& t : tasks_) t->context->cancelled_ = true;
  }
  work_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

int TaskRunner::Submit(std::string name, Job job) {
  int id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = next_id_++;
    auto t = std::make_shared<Task>();
    t->id = id;
    t->name = std::move(name);
    t->job = std::move(job);
    tasks_.push_back(std::move(t));
  }
  work_cv_.notify_one();
  return id;
}

void TaskRunner::Cancel(int id) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = tasks_.begin(); it != tasks_.end(); ++it) {
    if ((*it)->id != id) continue;
    (*it)->context->cancelled_ = true;
    if (!(*it)->running) tasks_.erase(it);  // never started: just forget it
    break;
  }
  idle_cv_.notify_all();
}

void TaskRunner::CancelAll() {
  std::vector<int> ids;
  for (const auto& t : Snapshot()) ids.push_back(t.id);
  for (int id : ids) Cancel(id);
}

std::vector<TaskInfo> TaskRunner::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TaskInfo> out;
  for (const auto& t : tasks_) {
    TaskInfo info;
    info.id = t->id;
    info.name = t->name;
    info.running = t->running;
    info.cancelling = t->context->Cancelled();
    std::lock_guard<std::mutex> plock(t->context->mutex_);
    info.progress = t->context->progress_;
    info.detail = t->context->detail_;
    out.push_back(std::move(info));
  }
  return out;
}

bool TaskRunner::Busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !tasks_.empty() || finished_count_ > 0;
}

int TaskRunner::Drain(CommandQueue& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& c : finished_) out.Push(std::move(c));
  finished_.clear();
  return std::exchange(finished_count_, 0);
}

void TaskRunner::WaitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return tasks_.empty(); });
}

void TaskRunner::WorkerLoop() {
  for (;;) {
    std::shared_ptr<Task> task;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_cv_.wait(lock, [this] {
        if (stop_) return true;
        return std::any_of(tasks_.begin(), tasks_.end(), [](auto& t) { return !t->running; });
      });
      if (stop_) return;
      for (auto& t : tasks_)
        if (!t->running) {
          task = t;
          break;
        }
      task->running = true;
    }
    CommandPtr result;
    try {
      result = task->job(*task->context);
    } catch (const std::exception& e) {
      result = std::make_unique<SetStatusCommand>(task->name + " failed: " + e.what(), true);
    }
    std::function<void()> wake;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!task->context->Cancelled()) {
        if (result) finished_.push_back(std::move(result));
        ++finished_count_;
      }
      tasks_.erase(std::remove(tasks_.begin(), tasks_.end(), task), tasks_.end());
      wake = wake_;
    }
    idle_cv_.notify_all();
    if (wake) wake();
  }
}

}  // namespace panopose::ui
