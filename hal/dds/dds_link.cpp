#include "hal/dds/dds_link.hpp"

#include <dds/dds.h>

#include <atomic>
#include <mutex>
#include <thread>

#include <time.h>

#include "hal/dds/sample_wire.hpp"
#include "platform/sync/spsc_ring.hpp"
#include "platform/sync/triple_buffer.hpp"

namespace midaas::hal::dds {
namespace {

// A publisher that restarts begins again at sequence 1; older samples within this window of the
// newest are reordered or duplicated datagrams and are dropped.
constexpr std::uint64_t kRestartGap = 1000;

std::string dds_failure(const char* call, dds_return_t rc) {
  return std::string(call) + " failed: " + dds_strretcode(rc);
}

// Creates the domain with an explicit configuration once per process; later opens reuse it.
Status ensure_domain(const DdsLinkConfig& c) {
  if (c.config_xml.empty())
    return {};
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  const dds_entity_t d = dds_create_domain(c.domain_id, c.config_xml.c_str());
  if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) {
    return make_error("DDS domain " + std::to_string(c.domain_id),
                      dds_failure("dds_create_domain", d) + " (check config_xml)");
  }
  return {};
}

// Samples: best effort, keep last 1, volatile: the newest sample is all the loop wants; a lost
// one is superseded by the next within one period.
dds_qos_t* newest_value_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

// Status: reliable, a few deep: every verdict is news to the ground station, and they come
// seconds apart (never from the loop's thread). Transient-local so a station that joins late
// still gets the last ones.
dds_qos_t* status_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  // Cyclone keeps historical data by the durability-service history, not the writer's (whose
  // default would hand a late station only the newest).
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 16, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

template <class Sample>
struct Wire;

template <>
struct Wire<SensorSample> {
  using Type = MidaasDds_SensorSample;
  static const dds_topic_descriptor_t* desc() { return &MidaasDds_SensorSample_desc; }
  static const std::string& topic(const DdsLinkConfig& c) { return c.sensor_topic; }
  static dds_qos_t* qos() { return newest_value_qos(); }
};

template <>
struct Wire<PilotCommand> {
  using Type = MidaasDds_PilotCommand;
  static const dds_topic_descriptor_t* desc() { return &MidaasDds_PilotCommand_desc; }
  static const std::string& topic(const DdsLinkConfig& c) { return c.pilot_topic; }
  static dds_qos_t* qos() { return newest_value_qos(); }
};

template <>
struct Wire<AdaptationStatus> {
  using Type = MidaasDds_AdaptationStatus;
  static const dds_topic_descriptor_t* desc() { return &MidaasDds_AdaptationStatus_desc; }
  static const std::string& topic(const DdsLinkConfig& c) { return c.status_topic; }
  static dds_qos_t* qos() { return status_qos(); }
};

// Participant + topic shared by publisher and subscriber set-up; deleting the participant
// deletes everything under it.
template <class Sample>
Result<dds_entity_t> open_topic(const DdsLinkConfig& c, dds_entity_t& participant) {
  const std::string where =
      "DDS topic \"" + Wire<Sample>::topic(c) + "\" (domain " + std::to_string(c.domain_id) + ")";
  if (Status s = ensure_domain(c); !s)
    return s.error();
  participant = dds_create_participant(c.domain_id, nullptr, nullptr);
  if (participant < 0)
    return make_error(where, dds_failure("dds_create_participant", participant));
  const dds_entity_t topic = dds_create_topic(participant, Wire<Sample>::desc(),
                                              Wire<Sample>::topic(c).c_str(), nullptr, nullptr);
  if (topic < 0) {
    dds_delete(participant);
    return make_error(where, dds_failure("dds_create_topic", topic));
  }
  return topic;
}

template <class Sample>
class DdsPublisher final : public Sink<Sample> {
 public:
  DdsPublisher(dds_entity_t participant, dds_entity_t writer)
      : participant_(participant), writer_(writer) {}
  ~DdsPublisher() override { dds_delete(participant_); }
  DdsPublisher(const DdsPublisher&) = delete;
  DdsPublisher& operator=(const DdsPublisher&) = delete;

  bool publish(const Sample& sample) override {
    typename Wire<Sample>::Type w{};
    to_wire(sample, w);
    if (dds_write(writer_, &w) < 0) {
      ++failures_;
      return false;
    }
    ++published_;
    return true;
  }
  LinkStatistics stats() const override {
    LinkStatistics s;
    s.published = published_;
    s.publish_failures = failures_;
    return s;
  }

 private:
  dds_entity_t participant_;
  dds_entity_t writer_;
  std::uint64_t published_ = 0;
  std::uint64_t failures_ = 0;
};

// How a subscriber hands samples on. Newest value (sensors, pilot): a wait-free slot the loop
// reads, older sequences dropped as reordered datagrams. In order (status): a ring each sample
// passes through once, every sequence accepted.
template <class Sample>
class NewestValue : public Source<Sample> {
 public:
  using Interface = Source<Sample>;
  static constexpr bool kRejectStale = true;
  bool latest(Sample& out) override { return slot_.read(out) != 0; }

 protected:
  bool put(const Sample& s) {
    slot_.publish(s);
    return true;
  }

 private:
  platform::TripleBuffer<Sample> slot_;
};

template <class Sample>
class InOrder : public Queue<Sample> {
 public:
  using Interface = Queue<Sample>;
  static constexpr bool kRejectStale = false;
  bool next(Sample& out) override { return ring_.try_pop(out); }

 protected:
  bool put(const Sample& s) { return ring_.try_push(s); }

 private:
  platform::SpscRing<Sample, 32> ring_;
};

// The reader thread waits on a waitset, takes each sample into a preallocated buffer and hands
// it to the delivery; the reader of the link (the loop, a station) only reads that.
template <class Sample, template <class> class Delivery>
class DdsSubscriber final : public Delivery<Sample> {
 public:
  DdsSubscriber(dds_entity_t participant, dds_entity_t reader, dds_entity_t waitset,
                dds_entity_t stop)
      : participant_(participant), reader_(reader), waitset_(waitset), stop_(stop) {
    thread_ = std::thread([this] { run(); });
  }
  ~DdsSubscriber() override {
    dds_set_guardcondition(stop_, true);
    thread_.join();
    dds_delete(waitset_);
    dds_delete(stop_);
    dds_delete(participant_);
  }
  DdsSubscriber(const DdsSubscriber&) = delete;
  DdsSubscriber& operator=(const DdsSubscriber&) = delete;

  LinkStatistics stats() const override {
    LinkStatistics s;
    s.received = received_.load(std::memory_order_relaxed);
    s.rejected = rejected_.load(std::memory_order_relaxed);
    s.last_sequence = last_sequence_.load(std::memory_order_relaxed);
    s.last_receive_time_ns = last_receive_ns_.load(std::memory_order_relaxed);
    return s;
  }

 private:
  void run() {
    typename Wire<Sample>::Type w{};
    Sample sample{};
    dds_attach_t triggered[2];
    for (;;) {
      dds_waitset_wait(waitset_, triggered, 2, DDS_SECS(1));
      bool stop = false;
      dds_read_guardcondition(stop_, &stop);
      if (stop)
        return;
      void* buffer = &w;
      dds_sample_info_t info;
      while (dds_take(reader_, &buffer, &info, 1, 1) > 0) {
        if (!info.valid_data)
          continue;
        accept(w, sample);
      }
    }
  }

  void accept(const typename Wire<Sample>::Type& w, Sample& sample) {
    if (!from_wire(w, sample)) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const std::uint64_t last = last_sequence_.load(std::memory_order_relaxed);
    if (Delivery<Sample>::kRejectStale && received_.load(std::memory_order_relaxed) > 0 &&
        sample.sequence <= last && last - sample.sequence < kRestartGap) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (!this->put(sample)) {  // the queue is full: the reader fell behind
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    last_receive_ns_.store(static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec,
                           std::memory_order_relaxed);
    last_sequence_.store(sample.sequence, std::memory_order_relaxed);
    received_.fetch_add(1, std::memory_order_relaxed);
  }

  dds_entity_t participant_;
  dds_entity_t reader_;
  dds_entity_t waitset_;
  dds_entity_t stop_;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> last_sequence_{0};
  std::atomic<std::int64_t> last_receive_ns_{0};
  std::thread thread_;
};

template <class Sample>
Result<std::unique_ptr<Sink<Sample>>> open_publisher(const DdsLinkConfig& c) {
  dds_entity_t participant = 0;
  auto topic = open_topic<Sample>(c, participant);
  if (!topic)
    return topic.error();
  dds_qos_t* q = Wire<Sample>::qos();
  const dds_entity_t writer = dds_create_writer(participant, *topic, q, nullptr);
  dds_delete_qos(q);
  if (writer < 0) {
    dds_delete(participant);
    return make_error("DDS topic \"" + Wire<Sample>::topic(c) + "\"",
                      dds_failure("dds_create_writer", writer));
  }
  return std::unique_ptr<Sink<Sample>>(new DdsPublisher<Sample>(participant, writer));
}

template <class Sample, template <class> class Delivery>
Result<std::unique_ptr<typename Delivery<Sample>::Interface>> open_subscriber(
    const DdsLinkConfig& c) {
  const std::string where = "DDS topic \"" + Wire<Sample>::topic(c) + "\"";
  dds_entity_t participant = 0;
  auto topic = open_topic<Sample>(c, participant);
  if (!topic)
    return topic.error();
  dds_qos_t* q = Wire<Sample>::qos();
  const dds_entity_t reader = dds_create_reader(participant, *topic, q, nullptr);
  dds_delete_qos(q);
  auto fail = [&](const char* call, dds_return_t rc) {
    dds_delete(participant);
    return make_error(where, dds_failure(call, rc));
  };
  if (reader < 0)
    return fail("dds_create_reader", reader);
  dds_return_t rc = dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  if (rc < 0)
    return fail("dds_set_status_mask", rc);
  const dds_entity_t waitset = dds_create_waitset(participant);
  if (waitset < 0)
    return fail("dds_create_waitset", waitset);
  const dds_entity_t stop = dds_create_guardcondition(participant);
  if (stop < 0)
    return fail("dds_create_guardcondition", stop);
  if ((rc = dds_waitset_attach(waitset, reader, reader)) < 0)
    return fail("attach reader", rc);
  if ((rc = dds_waitset_attach(waitset, stop, stop)) < 0)
    return fail("attach guard", rc);
  return std::unique_ptr<typename Delivery<Sample>::Interface>(
      new DdsSubscriber<Sample, Delivery>(participant, reader, waitset, stop));
}

}  // namespace

std::string loopback_config_xml() {
  // Cyclone DDS 0.10 syntax: General/Interfaces/NetworkInterface. lo has no multicast, so
  // discovery is unicast to 127.0.0.1 over a small range of participant indices.
  return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "</Domain></CycloneDDS>";
}

Result<std::unique_ptr<SensorSink>> open_sensor_publisher(const DdsLinkConfig& c) {
  return open_publisher<SensorSample>(c);
}
Result<std::unique_ptr<SensorSource>> open_sensor_subscriber(const DdsLinkConfig& c) {
  return open_subscriber<SensorSample, NewestValue>(c);
}
Result<std::unique_ptr<PilotSink>> open_pilot_publisher(const DdsLinkConfig& c) {
  return open_publisher<PilotCommand>(c);
}
Result<std::unique_ptr<PilotSource>> open_pilot_subscriber(const DdsLinkConfig& c) {
  return open_subscriber<PilotCommand, NewestValue>(c);
}
Result<std::unique_ptr<AdaptationStatusSink>> open_status_publisher(const DdsLinkConfig& c) {
  return open_publisher<AdaptationStatus>(c);
}
Result<std::unique_ptr<AdaptationStatusQueue>> open_status_subscriber(const DdsLinkConfig& c) {
  return open_subscriber<AdaptationStatus, InOrder>(c);
}

}  // namespace midaas::hal::dds
