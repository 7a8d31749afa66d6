// Placeholder until the W-code core lands.
namespace weave::wcode { void placeholder() {} }
