// SPDX-License-Identifier: AGPL-3.0-or-later
// placeholder so the stage library exists before its first source lands; remove when it does
