#!/usr/bin/env python3
"""List the longest function bodies in Ember's sources (a readability check).

Usage: scripts/function_lengths.py [N] [paths...]   (default: 10, source/ include/)

A function is a brace block opened at namespace or class level after a signature
(a ')' before the '{', possibly followed by const/override/noexcept or a
constructor's initializer list). Lines are counted from the signature's first
line to the closing brace, as an editor shows them.
"""
import os
import re
import sys


def strip_comments_and_strings(text):
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i)); i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(''.join(ch if ch == '\n' else ' ' for ch in text[i:j])); i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + ' ' * (j - i - 1) + c); i = j + 1
        else:
            out.append(c); i += 1
    return ''.join(out)


def functions(path):
    text = strip_comments_and_strings(open(path, encoding='utf-8', errors='replace').read())
    results, stack = [], []  # stack entries: (kind, start_index)
    i = 0
    while i < len(text):
        c = text[i]
        if c == '{':
            # What precedes this brace, back to the previous ; { or }.
            j = i - 1
            while j >= 0 and text[j] not in ';{}':
                j -= 1
            head = text[j + 1:i]
            scope_is_container = all(k in ('namespace', 'class') for k, _, _ in stack)
            is_container = re.search(r'\b(namespace|class|struct|union|enum)\b[^()]*$', head) is not None
            is_function = (not is_container and scope_is_container and ')' in head and
                           not re.search(r'=\s*$', head.strip()))
            kind = 'namespace' if is_container else ('function' if is_function else 'block')
            start = j + 1
            while start < i and text[start].isspace():
                start += 1
            stack.append((kind, start, head))
        elif c == '}':
            if stack:
                kind, start, head = stack.pop()
                if kind == 'function':
                    first = text.count('\n', 0, start) + 1
                    last = text.count('\n', 0, i) + 1
                    name = re.sub(r'\s+', ' ', head.split('(')[0]).strip().split(' ')[-1]
                    results.append((last - first + 1, path, first, name))
        i += 1
    return results


def main():
    args = sys.argv[1:]
    count = 10
    if args and args[0].isdigit():
        count = int(args.pop(0))
    roots = args or ['source', 'include']
    found = []
    for root in roots:
        for folder, _, files in os.walk(root):
            for f in files:
                if f.endswith(('.cc', '.h')):
                    found += functions(os.path.join(folder, f))
    found.sort(reverse=True)
    for lines, path, first, name in found[:count]:
        print(f'{lines:5d}  {name}  {path}:{first}')


if __name__ == '__main__':
    main()
