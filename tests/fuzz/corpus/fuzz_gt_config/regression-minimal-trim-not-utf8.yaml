trim: ÿ
