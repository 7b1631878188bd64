#include "hpn/studies/scoring_corpus.h"

#include <vector>

#include "hpn/internal/check.h"

namespace hpn::studies {

ScoringCorpus MakeScoringCorpus(inference::HabitsView habits, const Dataset& test) {
  ScoringCorpus corpus;
  corpus.metadata = test.metadata;
  corpus.table = test.Flatten();
  corpus.identification = inference::IdentifyOperators(habits, test);
  corpus.num_episodes = static_cast<int64_t>(test.episodes.size());
  return corpus;
}

ScoringCorpus ReadScoringCorpus(inference::HabitsView habits, EpisodeStream& test, int64_t max_chunk_bytes) {
  ScoringCorpus corpus;
  corpus.metadata = test.metadata();
  std::vector<Eigen::RowVectorXd> evidence;  // per episode: K log-likelihoods
  std::vector<int> operator_ids;
  corpus.table = ReadTransitionTable(test, max_chunk_bytes, [&](const Episode& e) {
    evidence.push_back(inference::EpisodeLogLikelihood(habits, e));
    operator_ids.push_back(e.operator_id);
  });
  if (evidence.empty()) hpn::internal::ThrowInvalidArgument("ReadScoringCorpus", "the stream has no episodes.");
  Eigen::MatrixXd by_episode(evidence.size(), habits.num_operators());
  for (size_t i = 0; i < evidence.size(); ++i) by_episode.row(i) = evidence[i];
  corpus.identification = inference::IdentifyFromEvidence(by_episode, operator_ids);
  corpus.num_episodes = static_cast<int64_t>(evidence.size());
  return corpus;
}

}  // namespace hpn::studies
