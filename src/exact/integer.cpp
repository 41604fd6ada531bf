#include "systole/exact/integer.hpp"

#include "systole/errors.hpp"

#include <limits>
#include <stdexcept>

namespace systole::exact {

namespace {
mpz_class from_int64(std::int64_t v) {
  mpz_class r;
  // mpz_set_si takes long, which is 64-bit on every platform we build for.
  static_assert(sizeof(long) == 8, "systole assumes LP64");
  mpz_set_si(r.get_mpz_t(), static_cast<long>(v));
  return r;
}
}  // namespace

Integer::Integer(const mpz_class& v) : big_(v) {
  normalize();
}

void Integer::normalize() {
  if (big_ && mpz_fits_slong_p(big_->get_mpz_t())) {
    small_ = mpz_get_si(big_->get_mpz_t());
    big_.reset();
  }
}

std::optional<std::int64_t> Integer::to_int64() const {
  if (!big_) return small_;
  return std::nullopt;
}

mpz_class Integer::to_mpz() const {
  return big_ ? *big_ : from_int64(small_);
}

std::string Integer::to_string() const {
  return big_ ? big_->get_str() : std::to_string(small_);
}

int Integer::sign() const {
  if (big_) return sgn(*big_);
  return (small_ > 0) - (small_ < 0);
}

Integer& Integer::operator+=(const Integer& o) {
  std::int64_t r;
  if (!big_ && !o.big_ && !__builtin_add_overflow(small_, o.small_, &r)) {
    small_ = r;
    return *this;
  }
  big_ = to_mpz() + o.to_mpz();
  normalize();
  return *this;
}

Integer& Integer::operator-=(const Integer& o) {
  std::int64_t r;
  if (!big_ && !o.big_ && !__builtin_sub_overflow(small_, o.small_, &r)) {
    small_ = r;
    return *this;
  }
  big_ = to_mpz() - o.to_mpz();
  normalize();
  return *this;
}

Integer& Integer::operator*=(const Integer& o) {
  std::int64_t r;
  if (!big_ && !o.big_ && !__builtin_mul_overflow(small_, o.small_, &r)) {
    small_ = r;
    return *this;
  }
  big_ = to_mpz() * o.to_mpz();
  normalize();
  return *this;
}

Integer Integer::operator-() const {
  return Integer(0) - *this;
}

Integer Integer::half() const {
  if (!big_) {
    SYSTOLE_ASSERT(!(small_ % 2 != 0), "Integer::half of the odd value " + std::to_string(small_));
    return Integer(small_ / 2);
  }
  SYSTOLE_ASSERT(!(mpz_odd_p(big_->get_mpz_t())), "Integer::half of an odd value");
  mpz_class r;
  mpz_divexact_ui(r.get_mpz_t(), big_->get_mpz_t(), 2);
  return Integer(r);
}

std::int64_t Integer::mod(std::int64_t m) const {
  if (!big_) {
    std::int64_t r = small_ % m;
    return r < 0 ? r + m : r;
  }
  return static_cast<std::int64_t>(mpz_fdiv_ui(big_->get_mpz_t(), static_cast<unsigned long>(m)));
}

std::size_t Integer::bit_length() const {
  if (!big_) {
    if (small_ == 0) return 0;
    std::uint64_t a = small_ < 0 ? static_cast<std::uint64_t>(-(small_ + 1)) + 1 : static_cast<std::uint64_t>(small_);
    return 64 - static_cast<std::size_t>(__builtin_clzll(a));
  }
  return mpz_sizeinbase(big_->get_mpz_t(), 2);
}

bool operator==(const Integer& a, const Integer& b) {
  if (!a.big_ && !b.big_) return a.small_ == b.small_;
  return a.to_mpz() == b.to_mpz();
}

bool operator<(const Integer& a, const Integer& b) {
  if (!a.big_ && !b.big_) return a.small_ < b.small_;
  return a.to_mpz() < b.to_mpz();
}

}  // namespace systole::exact
