# SPDX-License-Identifier: GPL-3.0-or-later
# pipeline tests (filled in by their issue).
