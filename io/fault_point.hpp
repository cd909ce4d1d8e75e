#pragma once
// Named moments inside the writes of a run directory (checkpoint, frame segment, event log,
// small files written atomically). The shipped binary's fault_point does nothing; the
// test-only binary `shearcell_faults` (tests/faults/) can pause at the n-th passage of one of
// them, so that a crash test can SIGKILL the process exactly there.
namespace shearcell {

// The moments, in the order a run meets them.
inline constexpr const char* kFaultPoints[] = {
    "checkpoint.half_written",  // some datasets of ckpt_*.h5.tmp written, the file still open
    "checkpoint.unlogged",      // ckpt_*.h5 renamed into place, its event not yet logged
    "frame.half_appended",      // positions of a frame appended, its other series not yet
    "segment.closed",           // a frame segment closed as .part, not yet renamed
    "event.half_written",       // half of an event line written to events.jsonl
    "event.unheaded",           // an event line written and synced, events.head not updated
    "file.tmp_written",         // FILE.tmp of an atomic write complete, not yet renamed
};

void fault_point(const char* where);

}  // namespace shearcell
