// Placeholder until the runtime lands.
namespace weave::runtime { void placeholder() {} }
