// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-image: retextures a still image (placeholder until the CLI lands).
int main() { return 0; }
