#include "nearfar/util/memory_budget.h"

#include <gtest/gtest.h>

#include "nearfar/util/file.h"
#include "tests/file_helpers.h"

#include <cstdlib>
#include <string>

namespace nearfar {
namespace {

// Sets NEARFAR_MAX_MEMORY_GB for one test and restores it afterwards.
class BudgetVariable {
 public:
  explicit BudgetVariable(const char* value) {
    if (const char* old = std::getenv(kMemoryBudgetVariable)) old_ = old, had_ = true;
    if (value) setenv(kMemoryBudgetVariable, value, 1);
    else unsetenv(kMemoryBudgetVariable);
  }
  ~BudgetVariable() {
    if (had_) setenv(kMemoryBudgetVariable, old_.c_str(), 1);
    else unsetenv(kMemoryBudgetVariable);
  }

 private:
  std::string old_;
  bool had_ = false;
};

TEST(MemoryBudget, DefaultIsThreeQuartersOfPhysicalMemory) {
  BudgetVariable unset(nullptr);
  ASSERT_GT(physical_memory_bytes(), 0);
  EXPECT_DOUBLE_EQ(memory_budget_bytes(), 0.75 * physical_memory_bytes());
  EXPECT_NE(memory_budget_hint().find("3/4 of the machine's"), std::string::npos);
}

TEST(MemoryBudget, VariableSetsItAndMessagesSayHowToRaiseIt) {
  BudgetVariable set("2.5");
  EXPECT_DOUBLE_EQ(memory_budget_bytes(), 2.5e9);
  EXPECT_NO_THROW(check_memory(2.5e9, SourceLocation{"a.png"}, "decoding"));
  try {
    check_memory(3e9, SourceLocation{"a.png"}, "decoding this 65536x65536 image");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "a.png: decoding this 65536x65536 image would need 3.0 GB, more than the memory limit of "
                           "2.5 GB (set by --max-memory or NEARFAR_MAX_MEMORY_GB); raise it with --max-memory GB or NEARFAR_MAX_MEMORY_GB=GB");
  }
}

// An xz bomb: 4 MB of zeros in a few hundred bytes, refused at a 1 MB budget while decompressing.
class XzBomb : public testing::TempDirTest {};

TEST_F(XzBomb, DecompressionStopsAtTheBudget) {
  const auto path = write("zeros.ply.xz", testing::xz_compress(std::string(4 << 20, '\0')));
  {
    BudgetVariable set("0.001");
    try {
      read_file_bytes(path);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("zeros.ply.xz: decompressing this xz file would need"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(read_file_bytes(path).size(), size_t(4 << 20));
}

TEST(MemoryBudget, RejectsABadVariable) {
  for (const char* bad : {"abc", "0", "-3", "4GB", "inf"}) {
    BudgetVariable set(bad);
    EXPECT_THROW(memory_budget_bytes(), Error) << bad;
  }
}

}  // namespace
}  // namespace nearfar
