#!/usr/bin/env bash
# Writes bash completion for wildocc from its own --help: the subcommands,
# then each subcommand's flags (and files/folders for everything else).
#   packaging/make-completion.sh WILDOCC OUT_FILE
set -euo pipefail
wildocc="$1"; out="$2"
subs=$("$wildocc" --help | sed -n '/^Subcommands:/,$p' | tail -n +2 | awk 'NF {print $1}' | tr '\n' ' ')
flags_of() { "$wildocc" "$1" --help 2>/dev/null | grep -oE '^ +(-[a-zA-Z],)?--[a-z][a-z0-9-]*' | grep -oE -- '--[a-z0-9-]+' | sort -u | tr '\n' ' '; }
{
  echo "# bash completion for wildocc (written by packaging/make-completion.sh from wildocc --help)"
  echo "_wildocc() {"
  echo '  local cur="${COMP_WORDS[COMP_CWORD]}" sub="" w'
  echo '  for w in "${COMP_WORDS[@]:1:COMP_CWORD-1}"; do case "$w" in -*) ;; *) sub="$w"; break;; esac; done'
  echo '  if [[ -z "$sub" ]]; then'
  echo "    COMPREPLY=(\$(compgen -W \"$subs --help --version --threads\" -- \"\$cur\")); return"
  echo '  fi'
  echo '  local flags=""'
  echo '  case "$sub" in'
  for s in $subs; do echo "    $s) flags=\"$(flags_of "$s")\" ;;"; done
  echo '  esac'
  echo '  if [[ "$cur" == -* ]]; then COMPREPLY=($(compgen -W "$flags --threads" -- "$cur")); else COMPREPLY=($(compgen -f -- "$cur")); compopt -o filenames 2>/dev/null; fi'
  echo "}"
  echo "complete -F _wildocc wildocc"
} > "$out"
