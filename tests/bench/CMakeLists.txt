# SPDX-License-Identifier: GPL-3.0-or-later
# bench tests (filled in by their issue).
