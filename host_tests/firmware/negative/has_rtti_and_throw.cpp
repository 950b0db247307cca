// NEGATIVE TEST for keel_add_symbol_check: this object is compiled WITH exceptions and RTTI, so it
// defines typeinfo (_ZTI/_ZTS) and references __cxa_allocate_exception/__cxa_throw. The symbol
// check run on it must fail (WILL_FAIL), proving the check sees such symbols.
struct KeelNegativeBase {
  virtual ~KeelNegativeBase();
  virtual int f() const;
};
KeelNegativeBase::~KeelNegativeBase() = default;
int KeelNegativeBase::f() const { return 1; }

int keel_negative_throw(int x) {
  if (x > 0) throw x;
  return x;
}
