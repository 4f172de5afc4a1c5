#pragma once
// SkinGraph's graph runtime: the one header a program includes.
//
// THE CONTRACT
// ============
//
// Nodes and graphs. A node type (NodeTypeInfo) declares typed input ports,
// typed output ports and parameters with defaults, ranges and docs, and names
// a stateless NodeKernel. A Graph holds node instances with parameter values
// and links from outputs to inputs. Every edit is validated when it is made:
// unknown types, ports and parameters, out-of-range or ill-typed values,
// links between incompatible types and links that would close a cycle are
// refused with a GraphError (ParamError for values) whose message names the
// node, port or parameter and what is wrong. An edit computes nothing.
//
// Identity (the hash). The result of a node is identified by a 128-bit content
// hash of: its type's name and version; every parameter value; for file
// parameters, a fingerprint of the file (absolute path, size, modification
// time; a folder by its entries) or, for files it writes, the resolved
// output path; and, for each input, the port, the multi-input key, the output
// port it comes from and the hash of the node it comes from. Equal hashes mean
// equal results. So a kernel's outputs must depend on nothing else: no clocks,
// no globals, no unseeded randomness, no files but those its parameters name.
// A node type whose results change for the same parameters (a bug fix, a
// better algorithm) must bump its version. Hashing is cheap (no pixel is
// read), so the hashes of a whole graph are recomputed at every cook rather
// than stored and invalidated.
//
// Bypass. A bypassed node (GraphNode::bypassed, Bypass.h) runs no kernel:
// each output is the value on the first input of its type, and only those
// inputs are cooked; its hash covers its type and those inputs, not its
// parameters. A bypassed sink writes nothing.
//
// Graph instances. A node may be a preset placed as one node (GraphInstance.h):
// its ports and parameters come from the contents' named inputs, outputs and
// exposed parameters, and it computes nothing itself. A cook first flattens
// every instance into the contents' nodes under ids "instance/inner", with the
// exposed values applied, so each inner node is identified, cached and
// recomputed by its contents exactly as a top-level node is: an instance is
// hashed by what it holds, never by its name or where it lies, and inner
// nodes with one hash are one computation.
//
// Compute. NodeKernel::compute(ctx) is pure: it reads its parameters and
// inputs through the ComputeContext, sets every output, and neither keeps
// state between calls nor modifies its inputs (values are immutable and
// shared). It may run on any worker thread, concurrently with other nodes and
// other instances of its own type. Long computations call ctx.progress(f)
// every few milliseconds of work; that also polls cancellation and throws
// CancelledError, which the evaluator reports as a cancelled (dirty) node. A
// kernel reports failure by throwing any std::exception with a message that
// says what is wrong in the user's terms; that becomes the node's error and
// never escapes the cook. Sinks (SaveImage...) are the only kernels with side
// effects: they write the files their Write parameters name, and their results
// are never taken from a cache.
//
// Evaluation is pulled. Evaluator::cook(graph, targets) hashes the targets
// and everything upstream, then walks from the targets: a node whose hash is
// in the in-memory LRU cache (MemoryCache, a byte budget) or the optional
// on-disk cache (DiskCache) is served from there and nothing upstream of it
// runs; the others are computed, each once per cook however many consumers it
// has, independent branches in parallel on a TBB arena of `threads` workers.
// An edit therefore costs nothing until the next pull, which recomputes only
// the nodes whose hash changed: the edited node and what lies downstream of
// it. Setting a parameter back to an earlier value restores an earlier hash,
// a cache hit. A node that fails, or is missing a required input, ends in
// the Error state; nodes downstream of it end in Error saying which input
// failed; everything else still cooks.
//
// Partial results (incremental in space). A node whose hash changed still
// computes as a whole, but its kernel may reuse pieces of an earlier compute:
// it keys each piece (a region's share of a spline, a tile of a map) by a
// content hash derived from exactly what the piece depends on, the content
// hashes of the input values it reads (ComputeContext::inputHash), the
// parameters it uses and its type's version, and looks it up before
// computing it (ComputeContext::findPartial / storePartial). A piece found is
// the piece it would compute, so compute stays pure and the result is the
// same, bit for bit, as computing every piece; an edit then costs what it
// changes in space, not the whole map. Pieces live in the memory cache under
// the same budget and LRU, never on disk; with no budget none is kept.
//
// Status. Each node visited by a cook has a NodeStatus: dirty, computing (with
// progress 0..1), clean (with its source: computed, memory or disk cache), or
// error (with the message), plus its last compute time. A StatusBoard collects
// them for the editor; GraphObserver::dirtied() tells it which nodes an edit
// invalidated.
//
// Threading rules. A Graph is edited from one thread, and must not be edited
// while a cook reads it: a program that cooks in the background (the editor)
// cooks a copy (Graph is cheap to copy and copies carry no observers). Caches,
// the StatusBoard and CancelToken are thread-safe. Kernels may parallelise
// internally (TBB, cv::parallel_for_) and share the machine's cores with the
// cook's own parallelism through TBB's scheduler.
//
// docs/architecture.md describes how the modules fit together.

#include "AtomicFile.h"
#include "ComputeContext.h"
#include "DiskCache.h"
#include "Errors.h"
#include "Evaluator.h"
#include "Graph.h"
#include "GraphFile.h"
#include "GraphInstance.h"
#include "Hash.h"
#include "InstallLayout.h"
#include "JsonText.h"
#include "OutputPaths.h"
#include "MemoryCache.h"
#include "NodeRegistry.h"
#include "Proxy.h"
#include "NodeStatus.h"
#include "NodeType.h"
#include "Parameter.h"
#include "ExposeParam.h"
#include "Preset.h"
#include "Value.h"
#include "values/ImageValue.h"
#include "values/LabelMapValue.h"
#include "values/MeshValue.h"
#include "values/NormalMapValue.h"
#include "values/PhotoSetValue.h"
#include "values/ReportValue.h"
#include "values/TangentFramesValue.h"
