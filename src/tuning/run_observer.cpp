#include "fopid/tuning/run_observer.hpp"

#include <algorithm>

namespace fopid {

ObserverList::ObserverList(std::initializer_list<RunObserver*> observers) {
  for (RunObserver* observer : observers) {
    if (observer != nullptr) observers_.push_back(observer);
  }
}

void ObserverList::run_started(const RunStart& start) {
  for (RunObserver* observer : observers_) observer->run_started(start);
}

void ObserverList::batch_evaluated(const Progress& progress) {
  for (RunObserver* observer : observers_) observer->batch_evaluated(progress);
}

void ObserverList::generation_finished(const GenerationReport& report) {
  for (RunObserver* observer : observers_) observer->generation_finished(report);
}

void ObserverList::run_finished(const RunResult& result) {
  for (RunObserver* observer : observers_) observer->run_finished(result);
}

void ObserverList::validation_progress(std::size_t done, std::size_t total) {
  for (RunObserver* observer : observers_) observer->validation_progress(done, total);
}

bool ObserverList::stop_requested() {
  return std::any_of(observers_.begin(), observers_.end(),
                     [](RunObserver* observer) { return observer->stop_requested(); });
}

}  // namespace fopid
