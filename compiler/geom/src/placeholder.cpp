// Placeholder until the geometry passes land.
namespace weave::geom { void placeholder() {} }
