#pragma once
// Typed wrappers over the backends' raw entities. Included by transport.hpp only.

#include <condition_variable>
#include <mutex>
#include <utility>

namespace teleop::transport::detail {

// Wakes Subscriber::wait(). Shared between the vendor's listener thread and the subscriber.
class DataSignal {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    cv_.notify_one();
  }
  bool wait(Nanos timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [this] { return pending_; });
    pending_ = false;
    return got;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false;
};

template <class T>
class TypedPublisher final : public Publisher<T> {
 public:
  TypedPublisher(std::unique_ptr<RawWriter> raw, std::string topic)
      : raw_(std::move(raw)), topic_(std::move(topic)) {}
  bool publish(const T& sample) override { return raw_->write(&sample); }
  std::int32_t matched_count() const override { return raw_->matched_count(); }
  const std::string& topic() const override { return topic_; }

 private:
  std::unique_ptr<RawWriter> raw_;
  std::string topic_;
};

template <class T>
class TypedSubscriber final : public Subscriber<T> {
 public:
  TypedSubscriber(std::unique_ptr<RawReader> raw, std::shared_ptr<DataSignal> signal,
                  std::string topic)
      : raw_(std::move(raw)), signal_(std::move(signal)), topic_(std::move(topic)) {}
  bool take(T& sample, SampleInfo* info) override { return raw_->take(&sample, info); }
  bool wait(Nanos timeout) override { return signal_->wait(timeout); }
  std::int32_t matched_count() const override { return raw_->matched_count(); }
  const std::string& topic() const override { return topic_; }

 private:
  std::unique_ptr<RawReader> raw_;  // destroyed first: no listener call after this
  std::shared_ptr<DataSignal> signal_;
  std::string topic_;
};

}  // namespace teleop::transport::detail

namespace teleop::transport {

template <class T>
std::unique_ptr<Publisher<T>> Participant::create_publisher(const std::string& topic,
                                                            const Qos& qos,
                                                            EventHandler on_event) {
  validate(qos);
  return std::make_unique<detail::TypedPublisher<T>>(
      make_writer(kind_of<T>(), topic, qos, std::move(on_event)), topic);
}

template <class T>
std::unique_ptr<Subscriber<T>> Participant::create_subscriber(const std::string& topic,
                                                              const Qos& qos,
                                                              EventHandler on_event) {
  validate(qos);
  auto signal = std::make_shared<detail::DataSignal>();
  EventHandler handler = [signal, user = std::move(on_event)](const Event& e) {
    if (e.kind == EventKind::kDataAvailable) signal->notify();
    if (user) user(e);
  };
  auto raw = make_reader(kind_of<T>(), topic, qos, std::move(handler));
  return std::make_unique<detail::TypedSubscriber<T>>(std::move(raw), std::move(signal), topic);
}

}  // namespace teleop::transport
