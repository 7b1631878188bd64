// models/model_file.h (internal): what every hpn model file's loader checks -- kind and
// format version, integers, widths and vectors of the right length, weights and scales a
// training run can write -- each failure a hpn::DatasetError naming the file and field.
// model_io.cc (dynamics, habit, interface, flow) and pixel_model_io.cc use it.
#ifndef HPN_MODELS_MODEL_FILE_H_
#define HPN_MODELS_MODEL_FILE_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace hpn::models::model_file {

using Json = nlohmann::json;

// What a loaded model may hold. hpn trains networks on normalised inputs and outputs, so
// trained weights and biases are O(1); |w| <= 1e6 is far beyond any trained value and
// keeps a layer's |w x| sums far below float32's 3.4e38 on normalised inputs (scoring
// runs in float32 too). Without the bound a weight of 1e308 loads and scoring writes
// Inf and NaN. Normaliser means, scales and noise sigmas are in data units: a scale or
// sigma in [1e-12, 1e12] (training floors them at 1e-8 and 1e-9) keeps 1 / scale and
// (r / sigma)^2 finite in float32 for ordinary residuals; |mean| <= 1e12 likewise.
// The bounds refuse files no training run writes; they do not make every input safe.
constexpr double kMaxWeight = 1e6;
constexpr double kMaxMean = 1e12;
constexpr double kMinScale = 1e-12;
constexpr double kMaxScale = 1e12;

std::vector<double> ToVector(const Eigen::VectorXd& v);
Eigen::VectorXd ToEigen(const std::vector<double>& v);
// "prefix.key", or "key" at the top level; "field[i]".
std::string FieldName(const std::string& prefix, const std::string& key);
std::string ElementName(const std::string& field, size_t i);
// Shortest round-trip text ("1e+308").
std::string Format(double value);

void CheckFinite(double value, const std::string& source, const std::string& field);
// Every value finite with |value| <= bound; `what` says why the bound holds.
void CheckMagnitudes(const Eigen::VectorXd& values, double bound, const char* what, const std::string& source,
                     const std::string& field);
// Every value finite and in [kMinScale, kMaxScale] (normaliser scales, noise sigmas).
void CheckScales(const Eigen::VectorXd& values, const std::string& source, const std::string& field);

// An integer in [low, high] (only JSON integers: a JSON float such as 1e30 is refused).
int64_t IntegerValue(const Json& value, int64_t low, int64_t high, const std::string& source, const std::string& field);
int64_t GetInteger(const Json& j, const std::string& key, int64_t low, int64_t high, const std::string& source,
                   const std::string& prefix = "");
// An integer >= 1 that fits an int.
int GetDimension(const Json& j, const std::string& key, const std::string& source, const std::string& prefix = "");
// Layer widths (each >= 1); `min_size` entries at least.
std::vector<int> GetWidths(const Json& j, const std::string& key, size_t min_size, const std::string& source,
                           const std::string& prefix = "");
// A vector field of exactly `size` values (checked against the file's own array before
// anything is allocated from a dimension; size < 0 stands for "more than fit in an int").
Eigen::VectorXd GetVector(const Json& j, const std::string& key, int64_t size, const std::string& source,
                          const std::string& prefix);

// The file's JSON object; DatasetError if it is missing, empty, a dataset or not a JSON object.
Json ReadJsonObject(const std::filesystem::path& path);
// What every model file has: "hpn_model" == kind and a format version this build reads.
void CheckModelHeader(const Json& j, const std::string& kind, const std::string& source);
// ReadJsonObject, then CheckModelHeader.
Json ReadModelFile(const std::filesystem::path& path, const std::string& kind);

}  // namespace hpn::models::model_file

#endif  // HPN_MODELS_MODEL_FILE_H_
