#pragma once
// Resident memory of the process's own data, for bytes per particle.
namespace shakebox::bench {

// The proportional set size of the process's anonymous and shared-memory
// pages, bytes: a page mapped at several places counted once (the engine
// maps its shared buffers once per step in flight). Not the file-backed
// pages (code, libraries), whose share falls as other processes map the
// same libraries. The whole proportional set size where the kernel does not
// split it, the resident set where it gives neither.
double residentBytes();

// Gives the heap's free pages back to the system (malloc_trim), so that an
// engine built next is counted as it touches its memory: malloc would
// otherwise hand it pages an earlier engine left resident, and a small box
// would read as using almost nothing.
void releaseFreeHeap();

}  // namespace shakebox::bench
