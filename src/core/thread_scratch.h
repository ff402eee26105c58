// Buffers a thread keeps between calls of a big pass, so a repeated pass writes warm pages instead of fresh ones.
#pragma once
#include <cstddef>

namespace pv {

// Lends the calling thread's scratch S (a struct of buffers with `std::size_t bytes() const`) for one call. Fresh
// pages cost a fault each (on the 2-core VM a fifth of the face flags' time at 128^3), so buffers up to
// kKeepBytes stay with the thread; larger ones are freed after the call, so no big grid's scratch lingers. A lease
// taken while the thread's scratch is already lent (a TBB thread waiting in a nested loop runs another task) gets
// a scratch of its own. Contents are unspecified when lent: every user writes what it reads.
template <class S>
class ScratchLease {
public:
    static constexpr std::size_t kKeepBytes = std::size_t(64) << 20;
    ScratchLease() : slot_(mine().busy ? &own_ : &mine()) { slot_->busy = true; }
    ~ScratchLease() {
        slot_->busy = false;
        if (slot_->value.bytes() > kKeepBytes) slot_->value = S{};
    }
    ScratchLease(const ScratchLease&) = delete;
    ScratchLease& operator=(const ScratchLease&) = delete;
    S& operator*() { return slot_->value; }
    S* operator->() { return &slot_->value; }

private:
    struct Slot {
        S value;
        bool busy = false;
    };
    static Slot& mine() {
        thread_local Slot s;
        return s;
    }
    Slot* slot_;
    Slot own_;
};

}  // namespace pv
