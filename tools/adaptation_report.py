#!/usr/bin/python3
"""The adaptation thread's run log (JSON lines: midaas-fcs / midaas fly --adapt-log) as tables:
every cycle (trigger, window, outcome, set, time, reason or targets), its stage times, and every
rollback of the guard. `midaas report RUN` runs this.

    adaptation_report.py RUN.jsonl
"""
import json
import sys


def print_cycles(events):
    print(f"{'cycle':>5} {'trigger':<24} {'window to':>9} {'outcome':<8} {'set':>4} "
          f"{'ms':>6}  reason / targets (zeta reported)")
    for c in events:
        if c["event"] == "rollback":
            print(f"{'':>5} {'guard rollback':<24} {c['time_s']:>9.2f} {'':<8} "
                  f"{c['published_version']:>4} {'':>6}  set {c['from_version']} -> "
                  f"{c['to_version']}: flexible response {c['level_before']:.3g} -> "
                  f"{c['level_now']:.3g}")
            continue
        what = c["reason"] if c["outcome"] != "adopt" else ", ".join(
            f"{t['hz']:.2f} Hz {t['status']} {t['zeta_reported']:.3f}" for t in c["targets"])
        print(f"{c['cycle']:>5} {c['trigger']:<24} {c['window_end_s']:>9.2f} {c['outcome']:<8} "
              f"{c['version']:>4} {1e3 * c['seconds']:>6.0f}  {what}")


def print_stages(events):
    stages = sorted({k for c in events if c["event"] == "cycle" for k in c["stage_seconds"]})
    print(f"{'cycle':>5} " + " ".join(f"{s + ' ms':>14}" for s in stages))
    for c in events:
        if c["event"] == "cycle":
            print(f"{c['cycle']:>5} " + " ".join(
                f"{1e3 * c['stage_seconds'][s]:>14.1f}" if s in c["stage_seconds"]
                else f"{'-':>14}" for s in stages))


def main():
    try:
        with open(sys.argv[1]) as f:
            events = [json.loads(line) for line in f if line.strip()]
    except (OSError, ValueError, IndexError) as e:
        print(f"adaptation_report: {sys.argv[1] if len(sys.argv) > 1 else 'RUN.jsonl'}: {e}",
              file=sys.stderr)
        sys.exit(2)
    print_cycles(events)
    print()
    print_stages(events)


if __name__ == "__main__":
    main()
