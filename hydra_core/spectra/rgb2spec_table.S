/* Embeds the build-time sRGB -> sigmoid-polynomial table (tools/rgb2spec_opt.cpp writes it; the
   format is documented there and read by hydra_core/spectra/color.cpp). HF_RGB2SPEC_TABLE is the quoted
   path of the file, passed by hydra_core/CMakeLists.txt.
     hf_rgb2spec_table        first byte of the file (16-byte aligned, read-only data)
     hf_rgb2spec_table_size   uint64 byte count of the file */
    .section .rodata.hf_rgb2spec,"a",@progbits
    .balign 16
    .globl hf_rgb2spec_table
    .type hf_rgb2spec_table, @object
hf_rgb2spec_table:
    .incbin HF_RGB2SPEC_TABLE
hf_rgb2spec_table_end:
    .size hf_rgb2spec_table, hf_rgb2spec_table_end - hf_rgb2spec_table
    .balign 8
    .globl hf_rgb2spec_table_size
    .type hf_rgb2spec_table_size, @object
hf_rgb2spec_table_size:
    .quad hf_rgb2spec_table_end - hf_rgb2spec_table
    .size hf_rgb2spec_table_size, 8

    .section .note.GNU-stack,"",@progbits
