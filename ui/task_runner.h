// Background jobs with progress and cancel. A job runs on a worker thread and never
// touches AppState; it returns a Command, which the UI thread collects once per frame
// (Drain) and applies with the others. Cancelled jobs' results are dropped.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ui/command.h"

namespace panopose::ui {

// Handed to a running job: report progress, poll for cancellation.
class TaskContext {
 public:
  bool Cancelled() const { return cancelled_.load(); }
  // `fraction` in [0, 1]; `detail` is shown beside the progress bar.
  void SetProgress(float fraction, std::string detail = {});

 private:
  friend class TaskRunner;
  std::atomic<bool> cancelled_{false};
  mutable std::mutex mutex_;
  float progress_ = 0.f;
  std::string detail_;
};

struct TaskInfo {
  int id = 0;
  std::string name;
  float progress = 0.f;  // [0, 1]
  std::string detail;
  bool running = false;  // false: queued
  bool cancelling = false;
};

class TaskRunner {
 public:
  // A job: may throw (the message becomes an error status); returns a command to
  // apply on the UI thread, or null.
  using Job = std::function<CommandPtr(TaskContext&)>;

  explicit TaskRunner(int workers = 1);
  ~TaskRunner();  // cancels everything and joins the workers
  TaskRunner(const TaskRunner&) = delete;
  TaskRunner& operator=(const TaskRunner&) = delete;

  // Called from a worker whenever a result is ready (e.g. glfwPostEmptyEvent, to wake
  // an idle event loop). Set before submitting.
  void SetWakeCallback(std::function<void()> wake) { wake_ = std::move(wake); }

  int Submit(std::string name, Job job);  // returns the task id
  void Cancel(int id);
  void CancelAll();

  std::vector<TaskInfo> Snapshot() const;  // queued and running tasks, oldest first
  // Whether task `id` is still queued or running (false for 0, "no task").
  bool Live(int id) const {
    if (id == 0) return false;
    for (const TaskInfo& t : Snapshot())
      if (t.id == id) return true;
    return false;
  }
  bool Busy() const;                       // anything queued, running or undrained
  // UI thread: moves finished results into `out`; returns how many tasks finished.
  int Drain(CommandQueue& out);
  // Blocks until nothing is queued or running (tests, shutdown).
  void WaitIdle();

 private:
  struct Task {
    int id;
    std::string name;
    Job job;
    std::shared_ptr<TaskContext> context = std::make_shared<TaskContext>();
    bool running = false;
  };
  void WorkerLoop();

  mutable std::mutex mutex_;
  std::condition_variable work_cv_, idle_cv_;
  std::deque<std::shared_ptr<Task>> tasks_;  // queued and running
  std::vector<CommandPtr> finished_;
  int finished_count_ = 0;
  int next_id_ = 1;
  bool stop_ = false;
  std::function<void()> wake_;
  std::vector<std::thread> workers_;
};

}  // namespace panopose::ui
