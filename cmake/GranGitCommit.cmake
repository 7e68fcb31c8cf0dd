# Script mode (cmake -P), run at every build by the gran_git_commit target of formats/: writes
# OUTPUT, the definition of gran::formats::git_commit, from the checkout at SOURCE_DIR - 12 hex
# digits of HEAD, "-dirty" if tracked files have uncommitted changes, "unknown" outside git.
# OUTPUT is rewritten only when the commit changed, so an unchanged tree rebuilds nothing.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(commit)
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
else()
  set(commit "unknown")
endif()
file(WRITE "${OUTPUT}.new"
  "// Generated at build time by cmake/GranGitCommit.cmake: the commit stamped into every file.\n"
  "#include \"gran/formats/version.hpp\"\n\n"
  "namespace gran::formats {\n"
  "const char* const git_commit = \"${commit}\";\n"
  "}  // namespace gran::formats\n")
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")
