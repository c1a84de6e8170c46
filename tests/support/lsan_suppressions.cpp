// Linked into every executable of a sanitizer build: CLN (under GiNaC) allocates caches at
// static initialisation that it never frees. Those are the library's, not the project's.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libcln.so\nleak:libginac.so\n";
}

// Without the "Suppressions used" table at exit: the command's stderr stays what it says (tests
// compare it), and the suppressions above are known.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
