// Anchor of the ipack::vdb library, so the target exists before any level-set source does.
namespace ipack::vdb {}
