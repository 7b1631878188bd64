// hpn/studies/scoring_corpus.h: what reverse scoring reads of a test set.
//
// Scoring needs the test set's transitions (the candidate generators' pools: states,
// next states, actions, commands and ids), its metadata, and operator identification,
// which sums each episode's habit log-likelihoods. ReadScoringCorpus gathers all three
// from an EpisodeStream a chunk at a time, so that memory holds the pools and one chunk
// of at most `max_chunk_bytes`, never the rest of the corpus (its frames, or a second
// copy of its episodes). MakeScoringCorpus does the same from a Dataset in memory.
//
//   std::unique_ptr<EpisodeStream> in = OpenEpisodeStream("test.h5");
//   ScoringCorpus corpus = ReadScoringCorpus(habits, *in, ParseByteSize("256M", "--max-memory"));
//   corpus.table.Bytes();   // the pools' size, which the report states
#ifndef HPN_STUDIES_SCORING_CORPUS_H_
#define HPN_STUDIES_SCORING_CORPUS_H_

#include <cstdint>

#include "hpn/dataset.h"
#include "hpn/episode_stream.h"
#include "hpn/inference/model_concepts.h"
#include "hpn/inference/reverse_scorer.h"

namespace hpn::studies {

struct ScoringCorpus {
  DatasetMetadata metadata;
  TransitionTable table;                              // Dataset::Flatten's layout
  inference::OperatorIdentification identification;  // over the corpus's episodes
  int64_t num_episodes = 0;
};

ScoringCorpus MakeScoringCorpus(inference::HabitsView habits, const Dataset& test);
// Throws DatasetError as ReadDataset does (the stream's), and std::invalid_argument for
// an empty stream.
ScoringCorpus ReadScoringCorpus(inference::HabitsView habits, EpisodeStream& test, int64_t max_chunk_bytes);

}  // namespace hpn::studies

#endif  // HPN_STUDIES_SCORING_CORPUS_H_
