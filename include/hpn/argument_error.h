// hpn/argument_error.h: the exceptions a public function throws for a bad argument or
// option (STYLE: errors, channel 1).
//
// what() reads "<function>: <argument> <detail>", for developers. function(), argument()
// and detail() keep the parts apart, so a front end can put the check in its user's
// words: the hpn tool names its flag where the library names its field,
//
//   library   TrainOptions::Validate: validation_fraction is 0.95, but must be in [0, 0.9].
//   hpn       hpn train dynamics: error: --validation is 0.95, but must be in [0, 0.9].
//
// InvalidArgument (a std::invalid_argument) is for sizes, empty sets and options;
// DomainError (a std::domain_error) for values outside their domain.
#ifndef HPN_ARGUMENT_ERROR_H_
#define HPN_ARGUMENT_ERROR_H_

#include <stdexcept>
#include <string>

namespace hpn {

class ArgumentError {
 public:
  ArgumentError(std::string function, std::string argument, std::string detail)
      : function_(std::move(function)), argument_(std::move(argument)), detail_(std::move(detail)) {}
  virtual ~ArgumentError() = default;

  const std::string& function() const { return function_; }   // e.g. "TrainOptions::Validate"
  const std::string& argument() const { return argument_; }   // e.g. "validation_fraction"; may be empty
  const std::string& detail() const { return detail_; }       // e.g. "is 0.95, but must be in [0, 0.9]."
  // The message without the function: "<argument> <detail>".
  std::string message() const { return argument_.empty() ? detail_ : argument_ + " " + detail_; }

 protected:
  std::string Describe() const { return function_ + ": " + message(); }

 private:
  std::string function_, argument_, detail_;
};

// The check's exception as one of the standard ones, so callers may catch either.
template <typename Standard>
class ArgumentErrorOf : public Standard, public ArgumentError {
 public:
  ArgumentErrorOf(std::string function, std::string argument, std::string detail)
      : Standard(""), ArgumentError(std::move(function), std::move(argument), std::move(detail)), what_(Describe()) {}
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  std::string what_;
};

using InvalidArgument = ArgumentErrorOf<std::invalid_argument>;
using DomainError = ArgumentErrorOf<std::domain_error>;

}  // namespace hpn

#endif  // HPN_ARGUMENT_ERROR_H_
