// Placeholder until the HAL lands.
namespace weave::hal { void placeholder() {} }
