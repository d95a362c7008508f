#include "adapt/adaptation/cycle_report.hpp"

namespace midaas::adaptation {

const char* outcome_name(CycleOutcome o) {
  switch (o) {
    case CycleOutcome::adopt:
      return "adopt";
    case CycleOutcome::refused:
      return "refused";
    case CycleOutcome::failed:
      return "failed";
  }
  return "?";
}

}  // namespace midaas::adaptation
